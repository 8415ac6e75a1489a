// A rolling model is one new type and one registration line: a toy viscous rolling
// resistance, F_r = -mu_r |F_n| v_r / (1 m/s), added here to the toy spring law of
// toy_spring_law.h. Without friction only the couple acts on a spinning sphere resting on a
// faceplate: I dw/dt = -R* |F_r| with v_r = r w, so w = w0 exp(-(5/2) mu_r g t / (1 m/s)).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "engine/law_engine.h"
#include "engine/rolling_resistance.h"
#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "engine/with_rolling.h"
#include "tests/engine/engine_test_util.h"
#include "tests/engine/toy_spring_law.h"

namespace drumseg {

using testing::ToySpringLaw;

struct ToyViscousRolling {
  static constexpr const char* kName = "toy_viscous";
  static constexpr double kReferenceSpeed_mps = 1.0;
  using History = NoHistory;
  static constexpr int kHistoryWidth = 0;
  static constexpr std::array<double, 0> kHistorySwap = {};
  static constexpr bool hasSpring = false;
  template <bool>
  static void couple(const ContactPoint& p, ContactForce& f, NoHistory&) {
    const contact::RollingVelocity v = contact::rollingVelocity(p);
    const double c = -p.muRoll * f.normal / kReferenceSpeed_mps;
    contact::rollingCouple(p, c * v.x, c * v.y, c * v.z, f);
  }
};

DRUMSEG_REGISTER_ROLLING(ToySpringLaw, ToyViscousRolling);

namespace {

TEST(ToyRolling, RegisteredRollingModelSpinsDownExponentially) {
  SimParams p = testing::testParams();
  p.contact.model = ToySpringLaw::kName;
  p.contact.rolling.model = ToyViscousRolling::kName;
  p.material.rollingFaceplate = 0.1;
  Simulation sim(p);
  const double g = 9.81;
  SimulationAccess::setGravity(sim, {0, 0, -g});
  const double r = 1e-3, w0 = 100.0;
  const double delta = testing::sphereMass(p, r) * g / p.contact.kn_Npm;  // resting overlap
  const std::int64_t id = sim.addParticle({0, 0, -0.5 * p.drum.length_m + r - delta}, r, Species::Big);
  SimulationAccess::setAngularVelocity(sim, id, {0, w0, 0});
  const int steps = 10000;  // 0.2 s
  ASSERT_TRUE(sim.step(steps).ok());
  const double t = steps * p.integration.dt_s;
  const double expected = w0 * std::exp(-2.5 * p.material.rollingFaceplate * g * t / ToyViscousRolling::kReferenceSpeed_mps);
  const FrameState s = testing::stateOf(sim);
  EXPECT_NEAR(s.angularVelocity[0].y() / expected, 1.0, 0.01);  // 0.61 w0
  EXPECT_NEAR(s.velocity[0].norm(), 0.0, 1e-9);                 // no friction: no rolling off
}

}  // namespace
}  // namespace drumseg
