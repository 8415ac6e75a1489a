// A contact law is one new type and one registration line: a toy law (a pure linear spring, no
// damping, no friction) defined and registered here runs a Simulation, and its head-on
// collision lasts half the spring's period, pi sqrt(m*/k), with full rebound.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "engine/law_engine.h"
#include "engine/parameter_checks.h"
#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"
#include "tests/engine/toy_spring_law.h"

namespace drumseg {

using testing::ToySpringLaw;

namespace {

DRUMSEG_REGISTER_CONTACT_LAW(ToySpringLaw);

TEST(ToyContactLaw, RegisteredLawRunsAndCollidesForHalfItsSpringPeriod) {
  SimParams p = testing::testParams(0.05, 0.01, 1e-6);
  p.contact.model = ToySpringLaw::kName;
  Simulation sim(p);
  SimulationAccess::setGravity(sim, {0, 0, 0});
  const double ri = 1e-3, rj = 0.45e-3, v0 = 0.05, gap = 2e-6;
  sim.addParticle({-ri - gap, 0, 0}, ri, Species::Big, {v0, 0, 0});
  sim.addParticle({rj + gap, 0, 0}, rj, Species::Small, {-v0, 0, 0});
  int contactSteps = 0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    ASSERT_TRUE(sim.step(1).ok());
    const FrameState s = testing::stateOf(sim);
    const bool touching = (s.position[1] - s.position[0]).norm() < ri + rj;
    if (touching) ++contactSteps, touched = true;
    if (touched && !touching) break;
  }
  const double mi = testing::sphereMass(p, ri), mj = testing::sphereMass(p, rj), mEff = mi * mj / (mi + mj);
  const double halfPeriod = std::numbers::pi * std::sqrt(mEff / p.contact.kn_Npm);  // 2.6e-4 s: 260 steps
  // Whole steps of overlap: off by at most one step at each end.
  EXPECT_NEAR(contactSteps * p.integration.dt_s, halfPeriod, 2.0 * p.integration.dt_s);
  const FrameState s = testing::stateOf(sim);
  EXPECT_NEAR((s.velocity[1].x() - s.velocity[0].x()) / (2.0 * v0), 1.0, 1e-4);  // no damping
  EXPECT_EQ(s.angularVelocity[0].norm(), 0.0);                                     // no friction
}

}  // namespace
}  // namespace drumseg
