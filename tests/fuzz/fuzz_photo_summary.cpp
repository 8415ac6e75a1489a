// libFuzzer target: see tests/fuzz/fuzz_generated_text.h (drumseg::fuzz::photoSummaryCsv).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_generated_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)drumseg::fuzz::photoSummaryCsv(data, size);
  return 0;
}
