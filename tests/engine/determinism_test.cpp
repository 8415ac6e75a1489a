// Same input -> same bits; restart from checkpoint() continues bit for bit; 1 vs 2 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::sameBits;
using testing::stateOf;
using testing::testParams;

// A few hundred beads dropped into a small drum turning at 30 rpm: contacts, walls, rebuilds.
Simulation scene(int threads) {
  SimParams p = testParams(0.012, 0.005);
  p.drum.rpm = 30.0;
  p.integration.threads = threads;
  Simulation sim(p);
  testing::dropBeads(sim, 11, 400, 0.011, [](std::size_t k) { return k % 3 ? 0.43e-3 : 0.9e-3; });
  return sim;
}

TEST(Determinism, RestartFromCheckpointIsBitwiseIdentical) {
  Simulation a = scene(1);
  ASSERT_TRUE(a.step(1500).ok());
  const std::vector<std::uint8_t> bytes = a.checkpoint();
  ASSERT_TRUE(a.step(1500).ok());

  Simulation b(a.params());
  b.restore(bytes);
  EXPECT_EQ(b.stepCount(), 1500);
  ASSERT_TRUE(b.step(1500).ok());
  EXPECT_TRUE(sameBits(stateOf(a), stateOf(b)));
  EXPECT_EQ(a.drumAngle_rad(), b.drumAngle_rad());
  EXPECT_EQ(a.kineticEnergy_J(), b.kineticEnergy_J());
  EXPECT_EQ(a.checkpoint(), b.checkpoint());
}

TEST(Determinism, SameInputSameBitsAndThreadCountDoesNotChangeThem) {
  Simulation a = scene(1), b = scene(1), c = scene(2);
  ASSERT_TRUE(a.step(2000).ok());
  ASSERT_TRUE(b.step(2000).ok());
  ASSERT_TRUE(c.step(2000).ok());
  EXPECT_GT(a.kineticEnergy_J(), 0.0);
  EXPECT_TRUE(sameBits(stateOf(a), stateOf(b)));
  // The slab colouring sums every force in an order that does not depend on the threads.
  EXPECT_TRUE(sameBits(stateOf(a), stateOf(c)));
}

// The sweep's layouts: 3 threads (a segment with one thread), 4 (two segments that wait on
// each other), 5 (three); and step() calls of any length (the first and last step of a call
// are done apart from the sweep).
TEST(Determinism, AnySweepLayoutAndCallLengthGiveTheSameBits) {
  Simulation ref = scene(1);
  ASSERT_TRUE(ref.step(1200).ok());
  for (int threads : {3, 4, 5}) {
    Simulation s = scene(threads);
    ASSERT_TRUE(s.step(1200).ok());
    EXPECT_TRUE(sameBits(stateOf(ref), stateOf(s))) << threads << " threads";
  }
  Simulation pieces = scene(2);
  for (int done = 0; done < 1200;) {
    const int n = std::min(1200 - done, 1 + done % 97);
    ASSERT_TRUE(pieces.step(n).ok());
    done += n;
  }
  EXPECT_TRUE(sameBits(stateOf(ref), stateOf(pieces)));
}

// The AVX-512 distance pass (where the CPU has it) and the scalar one keep the same contacts.
TEST(Determinism, VectorAndScalarDistancePassGiveTheSameBits) {
  Simulation a = scene(2), b = scene(2);
  SimulationAccess::usePortableDistancePass(b, true);
  ASSERT_TRUE(a.step(1200).ok());
  ASSERT_TRUE(b.step(1200).ok());
  EXPECT_GT(a.kineticEnergy_J(), 0.0);
  EXPECT_TRUE(sameBits(stateOf(a), stateOf(b)));
}

TEST(Determinism, RestoreRefusesOtherPhysicsOrGarbage) {
  Simulation a = scene(1);
  ASSERT_TRUE(a.step(10).ok());
  SimParams other = a.params();
  other.material.muParticle = 0.5;
  Simulation b(other);
  EXPECT_THROW(b.restore(a.checkpoint()), std::invalid_argument);
  std::vector<std::uint8_t> cut = a.checkpoint();
  cut.resize(cut.size() / 2);
  Simulation c(a.params());
  EXPECT_THROW(c.restore(cut), std::invalid_argument);
}

}  // namespace
}  // namespace drumseg
