#pragma once
// Builders for test requests: Beast requests for the in-process handler and
// multipart/form-data bodies.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "http_types.hpp"

namespace adit::test {

inline server::Request make_request(server::http::verb method, const std::string& target,
                                    const std::string& body = "",
                                    const std::string& content_type = "",
                                    const std::map<std::string, std::string>& headers = {}) {
  server::Request req{method, target, 11};
  req.set(server::http::field::host, "test");
  if (!content_type.empty()) req.set(server::http::field::content_type, content_type);
  for (const auto& [k, v] : headers) req.set(k, v);
  req.body().assign(body.begin(), body.end());
  req.prepare_payload();
  return req;
}

struct Part {
  std::string name;
  std::string data;
  std::string filename;
};

inline std::string multipart_body(const std::string& boundary, const std::vector<Part>& parts) {
  std::string out;
  for (const auto& p : parts) {
    out += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + p.name + "\"";
    if (!p.filename.empty()) out += "; filename=\"" + p.filename + "\"";
    out += "\r\n\r\n" + p.data + "\r\n";
  }
  return out + "--" + boundary + "--\r\n";
}

inline std::string multipart_type(const std::string& boundary) {
  return "multipart/form-data; boundary=" + boundary;
}

}  // namespace adit::test
