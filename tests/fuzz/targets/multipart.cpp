// The multipart/form-data splitter: the first line is the Content-Type, the rest the body.

#include "multipart.hpp"
#include "../fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = adit::fuzz::text(data, size);
  const auto nl = all.find('\n');
  const std::string_view type = all.substr(0, nl);
  const std::string_view body = nl == std::string_view::npos ? "" : all.substr(nl + 1);
  try {
    const std::string boundary = adit::server::multipart_boundary(type);
    for (const auto& part : adit::server::parse_multipart(body, boundary))
      if (part.data.data() < body.data() ||
          part.data.data() + part.data.size() > body.data() + body.size())
        __builtin_trap();  // a part is a view into the body
  } catch (const adit::server::MultipartError&) {
  }
  return 0;
}
