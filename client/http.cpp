#include "http.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>

namespace adit::client {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

Url parse_url(const std::string& text) {
  const std::string scheme = "http://";
  if (text.rfind("https://", 0) == 0) {
    throw UsageError("--server " + text + ": https is not supported; use http:// (or a proxy)");
  }
  if (text.rfind(scheme, 0) != 0) {
    throw UsageError("--server " + text + ": expected http://HOST[:PORT]");
  }
  std::string rest = text.substr(scheme.size());
  const auto slash = rest.find('/');
  Url url;
  if (slash != std::string::npos) {
    url.prefix = rest.substr(slash);
    while (!url.prefix.empty() && url.prefix.back() == '/') url.prefix.pop_back();
    rest = rest.substr(0, slash);
  }
  if (!rest.empty() && rest.front() == '[') {
    const auto close = rest.find(']');
    if (close == std::string::npos) throw UsageError("--server " + text + ": unclosed '['");
    url.host = rest.substr(1, close - 1);
    if (close + 1 < rest.size() && rest[close + 1] == ':') url.port = rest.substr(close + 2);
  } else {
    const auto colon = rest.find(':');
    url.host = rest.substr(0, colon);
    if (colon != std::string::npos) url.port = rest.substr(colon + 1);
  }
  if (url.host.empty()) throw UsageError("--server " + text + ": no host");
  if (url.port.empty() || url.port.find_first_not_of("0123456789") != std::string::npos ||
      url.port.size() > 5) {
    throw UsageError("--server " + text + ": bad port '" + url.port + "'");
  }
  return url;
}

Reply request(const Url& url, const std::string& method, const std::string& path,
              const std::string& body, const std::map<std::string, std::string>& headers,
              const Progress& progress, double timeout_s) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  const std::string where = "http://" + url.host + ":" + url.port;
  try {
    tcp::resolver resolver(ioc);
    const auto endpoints = resolver.resolve(url.host, url.port);
    stream.expires_after(timeout);
    stream.connect(endpoints);
    http::request<http::string_body> req{http::string_to_verb(method), url.prefix + path, 11};
    req.set(http::field::host, url.host + ":" + url.port);
    req.set(http::field::user_agent, "adit/0.1");
    for (const auto& [k, v] : headers) req.set(k, v);
    req.body() = body;
    req.prepare_payload();
    http::request_serializer<http::string_body> sr{req};
    sr.limit(256 * 1024);
    std::size_t sent = 0;
    const std::size_t total = body.size();
    beast::error_code write_ec;
    while (!sr.is_done()) {
      sent += http::write_some(stream, sr, write_ec);
      if (write_ec) break;  // the server may have answered early (401, 413): read it
      if (progress) progress(std::min(sent, total), total);
    }
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::uint64_t{1} << 31);
    beast::error_code read_ec;
    http::read(stream, buffer, parser, read_ec);
    if (read_ec) throw boost::system::system_error(write_ec ? write_ec : read_ec);
    const auto& res = parser.get();
    Reply reply;
    reply.status = static_cast<int>(res.result_int());
    reply.content_type = std::string(res[http::field::content_type]);
    reply.body = res.body();
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    return reply;
  } catch (const boost::system::system_error& e) {
    throw NetworkError(where + ": " + e.code().message());
  }
}

}  // namespace adit::client
