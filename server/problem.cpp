#include "problem.hpp"

namespace adit::server {

nlohmann::json problem_document(http::status status, const std::string& detail,
                                const std::string& instance, const nlohmann::json& extra) {
  nlohmann::json doc{{"type", "about:blank"},
                     {"title", std::string(http::obsolete_reason(status))},
                     {"status", static_cast<int>(status)},
                     {"detail", detail}};
  if (!instance.empty()) doc["instance"] = instance;
  if (extra.is_object()) {
    for (const auto& [key, value] : extra.items()) doc[key] = value;
  }
  return doc;
}

Response problem_response(http::status status, const std::string& detail,
                          const std::string& instance, unsigned version, bool keep_alive,
                          const nlohmann::json& extra) {
  Response res{status, version};
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, kProblemJson);
  res.keep_alive(keep_alive);
  res.body() = problem_document(status, detail, instance, extra)
                   .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
               "\n";
  res.prepare_payload();
  return res;
}

Response json_response(http::status status, const nlohmann::json& body, unsigned version,
                       bool keep_alive) {
  Response res{status, version};
  res.set(http::field::server, kServerName);
  res.set(http::field::content_type, kJson);
  res.keep_alive(keep_alive);
  res.body() = body.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  res.prepare_payload();
  return res;
}

}  // namespace adit::server
