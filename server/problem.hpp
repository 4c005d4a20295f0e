#pragma once
// RFC 9457 problem details (application/problem+json) and the exception that carries
// one from deep inside request handling to the response.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "http_types.hpp"

namespace adit::server {

/// A request the server refuses: status, a detail a user can act on, and optional
/// extension members (e.g. "map", "map_version", "max_bytes").
class HttpError : public std::runtime_error {
 public:
  HttpError(http::status status, const std::string& detail, nlohmann::json extra = nullptr)
      : std::runtime_error(detail), status_(status), extra_(std::move(extra)) {}
  http::status status() const { return status_; }
  const nlohmann::json& extra() const { return extra_; }

 private:
  http::status status_;
  nlohmann::json extra_;
};

/// The problem document: type, title (the status phrase), status, detail, instance,
/// plus the members of `extra` (an object or null).
nlohmann::json problem_document(http::status status, const std::string& detail,
                                const std::string& instance, const nlohmann::json& extra);

/// A complete problem+json response.
Response problem_response(http::status status, const std::string& detail,
                          const std::string& instance, unsigned version, bool keep_alive,
                          const nlohmann::json& extra = nullptr);

/// A JSON response (application/json), pretty-printed with two spaces.
Response json_response(http::status status, const nlohmann::json& body, unsigned version,
                       bool keep_alive);

}  // namespace adit::server
