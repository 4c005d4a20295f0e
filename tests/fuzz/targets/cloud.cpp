// A point cloud reader on untrusted bytes: ADIT_FUZZ_FORMAT picks one (pcd, ply, las, xyz),
// or none for format detection. ReadError (UnsupportedFormat is one) is its refusal.

#include "../fuzz_target.hpp"
#include "adit/io/read.hpp"

namespace {

std::optional<adit::io::Format> forced() {
#if defined(ADIT_FUZZ_FORMAT)
  return adit::io::parse_format(ADIT_FUZZ_FORMAT);
#else
  return std::nullopt;
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto r = adit::io::read_cloud(std::as_bytes(std::span(data, size)), "fuzz", forced());
    for (std::size_t i = 0; i < r.cloud.size(); ++i)  // every point it returns is usable
      if (!r.cloud.points[i].allFinite()) __builtin_trap();
  } catch (const adit::io::ReadError&) {  // UnsupportedFormat included
  }
  return 0;
}
