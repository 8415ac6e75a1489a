// libFuzzer target: see tests/fuzz/fuzz_generated_text.h (drumseg::fuzz::studyMkText).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_generated_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)drumseg::fuzz::studyMkText(data, size);
  return 0;
}
