#pragma once
// One fuzz entry point per file in targets/: libFuzzer's signature, so that the same file
// builds a libFuzzer binary (bench/fuzz/run, clang) and a replay of its corpus (replay.cpp,
// in the test suite's gcc and sanitizer builds). A target returns 0; an input the code under
// test refuses with its documented exception is a pass, anything else (a crash, another
// exception, a sanitizer report) a finding.

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace adit::fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace adit::fuzz
