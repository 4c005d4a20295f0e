#pragma once
// A small, strict multipart/form-data parser (RFC 7578 over RFC 2046). Parts are views
// into the request body: nothing is copied. Anything malformed throws MultipartError
// with a detail naming the problem and where it is.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace adit::server {

class MultipartError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct MultipartPart {
  std::string name;          ///< Content-Disposition name
  std::string filename;      ///< Content-Disposition filename, may be empty
  std::string content_type;  ///< the part's Content-Type, may be empty
  std::string_view data;     ///< the part's bytes, a view into the body
};

struct MultipartLimits {
  std::size_t max_parts = 16;
  std::size_t max_header_bytes = 8192;  ///< per part
};

/// The boundary of a `multipart/form-data; boundary=...` content type (quoted or not);
/// throws MultipartError when the type is not multipart/form-data or the boundary is
/// missing, empty, longer than 70 characters or holds characters RFC 2046 forbids.
std::string multipart_boundary(std::string_view content_type);

/// Splits `body` into parts. Requires the first delimiter at the start of the body (or
/// after a preamble line), CRLF line ends, a Content-Disposition of form-data with a name
/// on every part, and the closing delimiter; throws MultipartError otherwise.
std::vector<MultipartPart> parse_multipart(std::string_view body, std::string_view boundary,
                                           const MultipartLimits& limits = {});

}  // namespace adit::server
