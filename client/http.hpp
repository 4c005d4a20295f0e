#pragma once
// The client's HTTP: a base URL and one blocking request with upload progress.

#include <functional>
#include <map>
#include <stdexcept>
#include <string>

namespace adit::client {

/// The network or the server failed (exit code 1).
class NetworkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The user gave something unusable (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Url {
  std::string host;
  std::string port = "80";
  std::string prefix;  ///< path before /v1/..., without a trailing slash
};

/// "http://HOST[:PORT][/prefix]"; throws UsageError (https is not supported).
Url parse_url(const std::string& text);

struct Reply {
  int status = 0;
  std::string content_type;
  std::string body;
};

/// Called as bytes go out: (sent, total).
using Progress = std::function<void(std::size_t sent, std::size_t total)>;

/// One request; throws NetworkError when the server cannot be reached or the reply is
/// not HTTP. `timeout_s` bounds the whole exchange.
Reply request(const Url& url, const std::string& method, const std::string& path,
              const std::string& body, const std::map<std::string, std::string>& headers,
              const Progress& progress, double timeout_s);

}  // namespace adit::client
