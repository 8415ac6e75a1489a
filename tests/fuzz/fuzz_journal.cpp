// libFuzzer target: see tests/fuzz/fuzz_entries.h (drumseg::fuzz::journal).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)drumseg::fuzz::journal(data, size);
  return 0;
}
