// Integrator: free fall against the parabola, energy conservation with e = 1 and no friction.
#include <gtest/gtest.h>


#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::stateOf;
using testing::testParams;

TEST(Integrator, FreeFallMatchesTheParabola) {
  SimParams p = testParams();
  Simulation sim(p);
  const Eigen::Vector3d x0(0.01, 0.03, 0.0), v0(0.2, 0.1, 0.01);
  sim.addParticle(x0, 1e-3, Species::Big, v0);
  for (int block = 1; block <= 5; ++block) {
    ASSERT_TRUE(sim.step(1000).ok());
    const double t = sim.time_s();
    const FrameState s = stateOf(sim);
    const Eigen::Vector3d g(0, -9.81, 0);
    const Eigen::Vector3d x = x0 + v0 * t + 0.5 * g * t * t;
    EXPECT_NEAR((s.position[0] - x).norm(), 0.0, 1e-12) << "t " << t;
    EXPECT_NEAR((s.velocity[0] - (v0 + g * t)).norm(), 0.0, 1e-12) << "t " << t;
    EXPECT_EQ(s.angularVelocity[0].norm(), 0.0);
  }
  EXPECT_NEAR(sim.time_s(), 5000 * 2e-5, 1e-15);
}

// 1e5 steps of 40 elastic, frictionless spheres bouncing in a drum at rest.
TEST(Integrator, EnergyDriftBelow1e3With_e1_NoFriction) {
  // kn = 800 N/m keeps the overlaps of the falling spheres below 10 % of r. The small-small
  // contact lasts 7.7e-5 s; at dt = 2.5e-6 s (31 steps per contact) the drift is 3.7e-4. The
  // error goes as dt^2 (1.0e-3 to 1.4e-3 at 5e-6 s, depending on the summation order, 1.3e-4
  // at 2e-6 s): Verlet's error at each contact's start and end, summed over the collisions.
  SimParams p = testParams(0.01, 0.005, 2.5e-6);
  p.contact.kn_Npm = 800.0;
  p.contact.kt_Npm = 800.0 * 2.0 / 7.0;
  p.material.restitution = 1.0;
  p.material.muParticle = p.material.muCylinder = p.material.muFaceplate = 0.0;
  Simulation sim(p);
  testing::dropBeads(sim, 7, 40, 0.008, [](std::size_t k) { return k % 2 ? 0.45e-3 : 0.9e-3; }, 0.1);
  ASSERT_TRUE(sim.step(1).ok());
  const double e0 = sim.kineticEnergy_J() + sim.potentialEnergy_J();
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    const Health h = sim.step(1000);
    ASSERT_TRUE(h.ok()) << h.message;
    const double e = sim.kineticEnergy_J() + sim.potentialEnergy_J();
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(sim.stepCount(), 100001);
  RecordProperty("worstRelativeEnergyError", std::to_string(worst));
}

}  // namespace
}  // namespace drumseg
