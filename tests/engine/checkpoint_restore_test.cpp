// Simulation::restore on damaged or crafted checkpoints: every field the step relies on is
// checked before the state is taken, with a message naming what is wrong (the fuzz target
// tests/fuzz/fuzz_checkpoint found states that restored and then made the step's cell index
// an out-of-range float-to-int conversion).
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

// Byte offsets of the arrays in a checkpoint (the layout of Simulation::checkpoint()).
enum Array { kFingerprint, kPosRadius, kVelocity, kOmega, kForce, kTorque, kMass, kInvMass, kInvInertia,
             kSpecies, kIdOf, kBuilt, kWallXi, kNbrOffset, kNbr, kHist, kSlabBegin, kCellStart, kArrays };
constexpr std::size_t kElement[kArrays] = {8, 8, 8, 8, 8, 8, 8, 8, 8, 1, 4, 8, 8, 4, 4, 8, 4, 4};

// Offset of the first element of array `a`.
std::size_t dataOffset(const std::vector<std::uint8_t>& bytes, Array a) {
  std::size_t at = 8;  // magic
  for (int k = 0;; ++k) {
    std::uint64_t n = 0;
    std::memcpy(&n, bytes.data() + at, 8);
    if (k == a) return at + 8;
    at += 8 + n * kElement[k];
    if (k == kFingerprint) at += 8 + 8 + 8 + 8 + 24 + 8 + 1;  // rpm, step, time, angle, gravity, rebuilds, flags
  }
}

template <typename T>
void poke(std::vector<std::uint8_t>& bytes, Array a, std::size_t index, T value) {
  std::memcpy(bytes.data() + dataOffset(bytes, a) + index * sizeof(T), &value, sizeof(T));
}

SimParams params() { return testing::testParams(0.012, 0.005); }

// A stepped scene: neighbour list, springs and forces valid.
std::vector<std::uint8_t> steppedCheckpoint() {
  Simulation sim(params());
  testing::dropBeads(sim, 5, 60, 0.011, [](std::size_t k) { return k % 2 ? 0.45e-3 : 0.9e-3; });
  EXPECT_TRUE(sim.step(400).ok());
  return sim.checkpoint();
}

std::string restoreError(const std::vector<std::uint8_t>& bytes) {
  Simulation sim(params());
  try {
    sim.restore(bytes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "restored";
}

TEST(CheckpointRestore, UntouchedCheckpointRestores) { EXPECT_EQ(restoreError(steppedCheckpoint()), "restored"); }

TEST(CheckpointRestore, RefusesBeadOutsideTheDrum) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke(b, kPosRadius, 4 * 3, 1e300);  // x of particle (internal index) 3
  EXPECT_EQ(restoreError(b).rfind("checkpoint: particle 3 at (1e+300, ", 0), 0u) << restoreError(b);
  EXPECT_NE(restoreError(b).find(") is outside the drum (radius 0.012 m, |z| <= 0.0025 m)"), std::string::npos)
      << restoreError(b);
}

TEST(CheckpointRestore, RefusesNonFiniteValues) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke(b, kTorque, 7, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(restoreError(b), "checkpoint: torque[7] is not finite");
}

TEST(CheckpointRestore, RefusesASpeedThatCrossesTheDrumInOneStep) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke(b, kVelocity, 3 * 2 + 1, 1e10);
  poke(b, kVelocity, 3 * 2, 0.0);
  poke(b, kVelocity, 3 * 2 + 2, 0.0);
  EXPECT_EQ(restoreError(b).rfind("checkpoint: particle 2: speed 1e+10 m/s", 0), 0u) << restoreError(b);
  EXPECT_NE(restoreError(b).find("m/s crosses the drum (0.024 m) in one step of 2e-05 s"), std::string::npos);
}

TEST(CheckpointRestore, RefusesAGravityThatCrossesTheDrumInOneStep) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  // gravity[3] sits after rpm, step, time and angle, before rebuilds and flags.
  const std::size_t gravityAt = dataOffset(b, kPosRadius) - 8 - 1 - 8 - 24;
  const double g[3] = {0.0, 0.0, 1e140};
  std::memcpy(b.data() + gravityAt, g, sizeof g);
  EXPECT_EQ(restoreError(b), "checkpoint: gravity of 1e+140 m/s^2 moves a bead across the drum in one step of 2e-05 s");
}

TEST(CheckpointRestore, RefusesAMassThatDoesNotFollowFromTheRadius) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke(b, kInvMass, 5, 1e30);
  EXPECT_EQ(restoreError(b).rfind("checkpoint: particle 5: mass or inertia does not follow from its radius ", 0), 0u)
      << restoreError(b);
  EXPECT_NE(restoreError(b).find(" m and the density"), std::string::npos);
}

TEST(CheckpointRestore, RefusesIdsThatAreNotAPermutation) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  std::int32_t first = 0;
  std::memcpy(&first, b.data() + dataOffset(b, kIdOf), 4);
  poke<std::int32_t>(b, kIdOf, 1, first);
  EXPECT_EQ(restoreError(b), "checkpoint: the particle ids are not a permutation of 0..59 (id " +
                                 std::to_string(first) + " at index 1)");
}

TEST(CheckpointRestore, RefusesASpeciesOtherThanBigOrSmall) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke<std::uint8_t>(b, kSpecies, 9, 7);
  EXPECT_EQ(restoreError(b), "checkpoint: particle 9: species 7 is neither 0 (big) nor 1 (small)");
}

TEST(CheckpointRestore, RefusesANeighbourEntryOutsideItsSlabs) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  std::int32_t entries = 0;
  std::memcpy(&entries, b.data() + dataOffset(b, kNbrOffset) + 60 * 4, 4);
  ASSERT_GT(entries, 0);
  // The first entry belongs to the first particle with neighbours; naming particle 0 (itself or
  // an earlier one) is outside (i, reach).
  poke<std::int32_t>(b, kNbr, 0, 0);
  EXPECT_EQ(restoreError(b).rfind("checkpoint: neighbour entry 0 of particle ", 0), 0u) << restoreError(b);
  EXPECT_NE(restoreError(b).find(" names particle 0, outside ("), std::string::npos) << restoreError(b);
  poke<std::int32_t>(b, kNbr, 0, 1000000);
  EXPECT_NE(restoreError(b).find("names particle 1000000, outside ("), std::string::npos) << restoreError(b);
}

TEST(CheckpointRestore, RefusesOffsetsThatDecrease) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  poke<std::int32_t>(b, kNbrOffset, 1, -5);
  EXPECT_EQ(restoreError(b), "checkpoint: neighbour offsets decrease at 1");
}

TEST(CheckpointRestore, ACountLargerThanTheBytesLeftIsTruncatedBeforeAnyAllocation) {
  std::vector<std::uint8_t> b = steppedCheckpoint();
  const std::uint64_t huge = std::uint64_t{1} << 60;
  std::memcpy(b.data() + dataOffset(b, kMass) - 8, &huge, 8);
  EXPECT_EQ(restoreError(b), "checkpoint: truncated");
}

}  // namespace
}  // namespace drumseg
