#pragma once
// The HTTP message types the server speaks. Request bodies are a std::vector<char>
// that Beast's vector_body reserves once from Content-Length (already checked against
// the body limit by the parser), so an upload is held exactly once.

#include <boost/beast/http.hpp>
#include <string_view>

namespace adit::server {

namespace http = boost::beast::http;

using RequestBody = http::vector_body<char>;
using Request = http::request<RequestBody>;
using RequestHeader = http::request_header<>;
using Response = http::response<http::string_body>;

inline constexpr std::string_view kJson = "application/json";
inline constexpr std::string_view kProblemJson = "application/problem+json";
inline constexpr std::string_view kServerName = "adit-server/0.1";

}  // namespace adit::server
