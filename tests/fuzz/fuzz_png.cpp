// libFuzzer target: see tests/fuzz/fuzz_entries.h (drumseg::fuzz::image).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)drumseg::fuzz::image(data, size);
  return 0;
}
