// TUM trajectory text; ReadError is its refusal.

#include "adit/io/tum.hpp"
#include "../fuzz_target.hpp"
#include "adit/io/read.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    adit::io::parse_tum(adit::fuzz::text(data, size), "fuzz.tum");
  } catch (const adit::io::ReadError&) {
  }
  return 0;
}
