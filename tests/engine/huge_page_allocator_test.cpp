// The engine's array allocator: large blocks on 2 MiB boundaries, small ones on cache lines,
// contents kept across growth and swaps.
#include "engine/huge_page_allocator.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace drumseg {
namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

TEST(HugePageAllocator, LargeBlocksStartOnAHugePageSmallOnesOnACacheLine) {
  HugeArray<double> large(200'000);  // 1.5 MiB: rounded to one 2 MiB page
  HugeArray<double> small(1'000);
  EXPECT_EQ(address(large.data()) % kHugePage, 0u);
  EXPECT_EQ(address(small.data()) % 64, 0u);
  EXPECT_EQ(hugePageReserved(200'000 * sizeof(double)), kHugePage);
  EXPECT_EQ(hugePageReserved(5 * kHugePage + 1), 6 * kHugePage);
  EXPECT_EQ(hugePageReserved(1000), 1000u);
}

TEST(HugePageAllocator, GrowthAcrossTheThresholdAndSwapsKeepTheValues) {
  HugeArray<std::int32_t> a;
  for (std::int32_t i = 0; i < 700'000; ++i) a.push_back(i);  // 2.8 MB: heap, then mapped blocks
  HugeArray<std::int32_t> b(3, 7);
  a.swap(b);
  ASSERT_EQ(b.size(), 700'000u);
  ASSERT_EQ(a.size(), 3u);
  for (std::int32_t i = 0; i < 700'000; i += 9973) EXPECT_EQ(b[i], i);
  EXPECT_EQ(b.back(), 699'999);
  EXPECT_EQ(a[2], 7);
  b.resize(10);  // shrinking keeps the block
  b.shrink_to_fit();  // back to the heap
  EXPECT_EQ(b[9], 9);
  EXPECT_EQ(address(b.data()) % 64, 0u);
}

}  // namespace
}  // namespace drumseg
