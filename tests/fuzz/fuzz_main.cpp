// libFuzzer entry point; ICARUS_FUZZ_HARNESS names the harness (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  icarus::fuzz::ICARUS_FUZZ_HARNESS(data, size);
  return 0;
}
