// Ground control point CSV; std::invalid_argument and ReadError are its refusals.

#include <stdexcept>

#include "../fuzz_target.hpp"
#include "adit/geo/control_points.hpp"
#include "adit/io/read.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    adit::geo::parse_control_points(adit::fuzz::text(data, size), "fuzz.csv");
  } catch (const std::invalid_argument&) {
  } catch (const adit::io::ReadError&) {
  }
  return 0;
}
