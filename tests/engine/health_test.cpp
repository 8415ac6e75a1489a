// Health: a blow-up stops the step loop and names the particle and what happened.
#include <gtest/gtest.h>

#include <limits>

#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::testParams;

TEST(Health, OverlapBeyondTheLimitStopsWithBothParticles) {
  Simulation sim(testParams());
  sim.addParticle({0.0, 0, 0}, 1e-3, Species::Big);
  sim.addParticle({0.02, 0, 0}, 1e-3, Species::Big);
  sim.addParticle({0.0 + 1.4e-3, 0, 0}, 1e-3, Species::Big);  // 0.6 mm overlap = 0.6 r
  const Health h = sim.step(10);
  EXPECT_EQ(h.kind, Health::Kind::Overlap);
  EXPECT_EQ(h.particleId, 0);
  EXPECT_EQ(h.step, 1);
  EXPECT_NE(h.message.find("particle 0 overlaps particle 2"), std::string::npos) << h.message;
  EXPECT_NE(h.message.find("0.25"), std::string::npos) << h.message;
}

TEST(Health, ParticleLeavingTheDrumStops) {
  Simulation sim(testParams());
  sim.addParticle({0.0, 0, 0}, 1e-3, Species::Big);
  sim.addParticle({0.035, 0, 0}, 1e-3, Species::Small, {500.0, 0, 0});  // 1 cm per step
  const Health h = sim.step(100);
  EXPECT_EQ(h.kind, Health::Kind::Escaped);
  EXPECT_EQ(h.particleId, 1);
  EXPECT_EQ(h.step, 2);
  EXPECT_NE(h.message.find("particle 1 left the drum"), std::string::npos) << h.message;
  EXPECT_EQ(sim.stepCount(), 2);
}

TEST(Health, NonFiniteStateStops) {
  Simulation sim(testParams());
  sim.addParticle({0.0, 0, 0}, 1e-3, Species::Big);
  ASSERT_TRUE(sim.step(5).ok());
  SimulationAccess::setGravity(sim, {0, std::numeric_limits<double>::quiet_NaN(), 0});
  const Health h = sim.step(5);
  EXPECT_EQ(h.kind, Health::Kind::NonFinite);
  EXPECT_EQ(h.particleId, 0);
  EXPECT_NE(h.message.find("non-finite"), std::string::npos) << h.message;
}

TEST(Health, OkRunReportsItsLastStep) {
  Simulation sim(testParams());
  sim.addParticle({0.0, 0, 0}, 1e-3, Species::Big);
  const Health h = sim.step(7);
  EXPECT_TRUE(h.ok());
  EXPECT_EQ(h.step, 7);
}

}  // namespace
}  // namespace drumseg
