#pragma once
// A small blocking HTTP/1.1 client for tests (Beast over a real TCP socket), plus raw
// socket helpers for sending malformed or incomplete requests.

#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace adit::test {

struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;  ///< names lower-cased
  std::string body;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

/// One request on a new connection. Throws boost::system::system_error on network errors.
HttpReply http_request(unsigned short port, const std::string& method, const std::string& target,
                       const std::string& body = "", const std::string& content_type = "",
                       const std::map<std::string, std::string>& headers = {});

/// A raw connection: write bytes, read whatever comes back until EOF or the timeout.
class RawConnection {
 public:
  explicit RawConnection(unsigned short port);
  void send(const std::string& bytes);
  /// Reads until the peer closes or `timeout` passes; returns what arrived.
  std::string read_all(std::chrono::milliseconds timeout);
  /// True when the peer has closed the connection (read returns EOF/reset) within `timeout`.
  bool closed_by_peer(std::chrono::milliseconds timeout);
  void close();

 private:
  boost::asio::io_context ioc_;
  boost::asio::ip::tcp::socket socket_;
};

/// The status code of the first HTTP response in `raw` (0 when there is none).
int status_of(const std::string& raw);

}  // namespace adit::test
