// The bench scene at a small size (the full case is DISABLED_: minutes to settle).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "engine/benchmark.h"

namespace drumseg {
namespace {

TEST(Benchmark, SmallDrumRunsAndReportsNumbers) {
  BenchSettings s;
  s.drumDiameter_m = 0.02;
  s.drumLength_m = 0.005;
  s.maxSettleTime_s = 0.3;
  s.warmupSteps = 10;
  s.timedSteps = 50;
  const std::vector<std::uint8_t> bed = settleBenchBed(s, 1);
  const BenchResult r = runBenchmark(s, bed, 1);
  EXPECT_EQ(r.threads, 1);
  EXPECT_GT(r.particles, 500u);
  EXPECT_GT(r.particleSteps_per_s, 0.0);
  EXPECT_GT(r.neighboursPerParticle, 2.0);
  EXPECT_GT(r.bytesPerParticle, 100.0);
  EXPECT_LT(r.bytesPerParticle, 6000.0);
  EXPECT_GE(r.rebuild_s, 0.0);
  EXPECT_LT(r.rebuild_s, r.wall_s);
  EXPECT_EQ(r.pieceMedian_per_s, 0.0);  // no pieces asked for

  // In pieces: 50 steps as 5 x 10, the pieces' median and fastest tenth reported.
  s.pieceSteps = 10;
  const BenchResult p = runBenchmark(s, bed, 1);
  EXPECT_EQ(p.steps, 50);
  EXPECT_GT(p.pieceMedian_per_s, 0.0);
  EXPECT_GE(p.pieceFastTenth_per_s, p.pieceMedian_per_s);
}

// The host probe: a bandwidth in a plausible range (0.1 GB/s to 10 TB/s), and bad input refused.
TEST(Benchmark, StreamProbeGivesABandwidth) {
  const double one = streamBandwidth_GBps(1, 1);
  EXPECT_GT(one, 0.1);
  EXPECT_LT(one, 1e4);
  EXPECT_THROW(streamBandwidth_GBps(0, 1), std::invalid_argument);
  EXPECT_THROW(streamBandwidth_GBps(1, 0), std::invalid_argument);
}

// Rounds: medians per thread count (odd and even numbers of rounds), each round's ratio to its
// own 1-thread run, and bad input refused.
TEST(Benchmark, RoundsAreSummarisedByMedians) {
  // Round 2 is a slow spell for 2 threads: its ratio is 1.2, the others' 1.9 and 2.0.
  const std::vector<std::vector<double>> three = {{1.0e7, 1.9e7}, {1.1e7, 1.32e7}, {0.9e7, 1.8e7}};
  const auto s = summarizeRounds(three);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].median_per_s, 1.0e7);
  EXPECT_DOUBLE_EQ(s[0].lowest_per_s, 0.9e7);
  EXPECT_DOUBLE_EQ(s[0].highest_per_s, 1.1e7);
  EXPECT_DOUBLE_EQ(s[0].medianSpeedup, 1.0);
  EXPECT_DOUBLE_EQ(s[1].median_per_s, 1.8e7);
  EXPECT_NEAR(s[1].medianSpeedup, 1.9, 1e-12);  // the ratios 1.9, 1.2, 2.0
  EXPECT_NEAR(s[1].lowestSpeedup, 1.2, 1e-12);
  EXPECT_NEAR(s[1].highestSpeedup, 2.0, 1e-12);
  // Four rounds: the mean of the middle two.
  const auto e = summarizeRounds({{1.0e7, 2.0e7}, {1.0e7, 1.6e7}, {1.0e7, 1.9e7}, {1.0e7, 1.7e7}});
  EXPECT_DOUBLE_EQ(e[1].median_per_s, 1.8e7);
  EXPECT_NEAR(e[1].medianSpeedup, 1.8, 1e-12);
  EXPECT_THROW(summarizeRounds({}), std::invalid_argument);
  EXPECT_THROW(summarizeRounds({{1.0e7, 2.0e7}, {1.0e7}}), std::invalid_argument);
  EXPECT_THROW(summarizeRounds({{1.0e7, 0.0}}), std::invalid_argument);
}

// The standard case: settles (or reads build dir's bench_bed.bin), then 1 thread and all.
TEST(Benchmark, DISABLED_StandardCase) {
  BenchSettings s;
  const std::string cache = std::string(DRUMSEG_BINARY_DIR) + "/bench_bed.bin";
  std::vector<std::uint8_t> bed;
  if (std::ifstream in(cache, std::ios::binary); in) bed.assign(std::istreambuf_iterator<char>(in), {});
  auto say = [](const std::string& m) { std::printf("%s\n", m.c_str()); std::fflush(stdout); };
  if (bed.empty()) {
    bed = settleBenchBed(s, 0, say);
    std::ofstream(cache, std::ios::binary).write(reinterpret_cast<const char*>(bed.data()), bed.size());
  }
  const BenchResult one = runBenchmark(s, bed, 1, say);
  const BenchResult all = runBenchmark(s, bed, 0, say);
  std::printf("ratio %d threads / 1 thread: %.3f\n", all.threads, all.particleSteps_per_s / one.particleSteps_per_s);
}

}  // namespace
}  // namespace drumseg
