// The gravity-only shortcut of the wall pass (particles that touch no wall and hold no wall
// spring) against the full wall loop, which runs for every particle while wall forces are
// recorded: the same bits, and a wall spring is cleared when its contact ends.
#include <gtest/gtest.h>

#include <cstring>

#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::sphereMass;
using testing::stateOf;
using testing::testParams;

bool sameBits(const FrameState& a, const FrameState& b) {
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(x[0]) * x.size()) == 0;
  };
  return eq(a.position, b.position) && eq(a.velocity, b.velocity) &&
         eq(a.angularVelocity, b.angularVelocity);
}

// Particle 0 slides along the back plate (gravity -z), then gravity turns to +z: it lifts
// off, crosses the 10 mm gap and lands on the front plate. Particle 1 is dragged by the
// cylinder of the turning drum, particle 2 flies free in the middle.
Simulation scene(bool recordWalls) {
  SimParams p = testParams();
  p.drum.rpm = 8.0;
  Simulation sim(p);
  SimulationAccess::setGravity(sim, {0, 0, -9.81});
  SimulationAccess::recordWallForces(sim, recordWalls);
  const double r = 1e-3;
  const double delta = sphereMass(p, r) * 9.81 / p.contact.kn_Npm;
  sim.addParticle({0, 0, -0.5 * p.drum.length_m + r - delta}, r, Species::Big, {0.05, 0, 0});
  sim.addParticle({0, -p.drum.radius_m + r - 1e-5, 0}, r, Species::Big);
  sim.addParticle({0.02, 0.01, 0}, 0.5e-3, Species::Small, {0.01, -0.02, 0});
  return sim;
}

TEST(WallPath, ShortcutGivesTheSameBitsAsTheFullWallLoop) {
  Simulation full = scene(true), fast = scene(false);
  ASSERT_TRUE(full.step(500).ok());
  ASSERT_TRUE(fast.step(500).ok());
  EXPECT_TRUE(sameBits(stateOf(full), stateOf(fast)));
  const Eigen::Vector3d backSpring = SimulationAccess::wallSpring(fast, 0, Wall::Back);
  EXPECT_GT(backSpring.norm(), 0.0);  // the sliding contact holds a spring
  EXPECT_EQ(backSpring, SimulationAccess::wallSpring(full, 0, Wall::Back));

  for (Simulation* s : {&full, &fast}) SimulationAccess::setGravity(*s, {0, 0, 9.81});
  // Off the back plate after a few steps; 2,000 steps (40 ms) reach the front plate.
  bool left = false, landed = false;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_TRUE(full.step(1).ok());
    ASSERT_TRUE(fast.step(1).ok());
    const FrameState s = stateOf(fast);
    const double halfL = 0.5 * fast.params().drum.length_m, r = s.radius_m[0];
    if (s.position[0].z() - r > -halfL) {
      left = true;
      // The contact ended: the spring is reset, exactly.
      ASSERT_EQ(SimulationAccess::wallSpring(fast, 0, Wall::Back), Eigen::Vector3d::Zero()) << k;
    }
    if (s.position[0].z() + r > halfL) landed = true;
  }
  EXPECT_TRUE(left);
  EXPECT_TRUE(landed);
  EXPECT_TRUE(sameBits(stateOf(full), stateOf(fast)));
  for (std::int64_t id = 0; id < 3; ++id)
    for (Wall w : {Wall::Cylinder, Wall::Back, Wall::Front})
      EXPECT_EQ(SimulationAccess::wallSpring(full, id, w), SimulationAccess::wallSpring(fast, id, w))
          << "particle " << id << " wall " << static_cast<int>(w);
}

}  // namespace
}  // namespace drumseg
