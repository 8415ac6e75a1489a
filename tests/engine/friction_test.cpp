// Friction and wall kinematics: rolling at 5/7 v0, the Coulomb limit at every step, a sphere
// at the bottom of the turning drum, spheres dragged by the rotating faceplates.
#include <gtest/gtest.h>

#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::sphereMass;
using testing::stateOf;
using testing::testParams;

constexpr double kRpm8_radps = 8.0 * 2.0 * 3.14159265358979323846 / 60.0;

// A sphere launched without spin along the back faceplate (gravity -z, drum at rest) slides,
// then rolls at 5/7 of its initial speed; |F_t| <= mu |F_n| at every step.
TEST(Friction, SphereLaunchedAlongFaceplateRollsAtFiveSeventhsOfV0) {
  SimParams p = testParams();
  Simulation sim(p);
  SimulationAccess::setGravity(sim, {0, 0, -9.81});
  SimulationAccess::recordWallForces(sim, true);
  const double r = 1e-3, v0 = 0.05;
  const double delta = sphereMass(p, r) * 9.81 / p.contact.kn_Npm;  // resting overlap
  sim.addParticle({0, 0, -0.5 * p.drum.length_m + r - delta}, r, Species::Big, {v0, 0, 0});
  const double mu = p.material.muFaceplate;
  int sliding = 0;
  for (int k = 0; k < 3000; ++k) {  // 60 ms; rolling starts after 2 v0 / (7 mu g) = 3.6 ms
    ASSERT_TRUE(sim.step(1).ok());
    const WallContactForce f = SimulationAccess::lastWallForce(sim, 0, Wall::Back);
    ASSERT_GT(f.normal_N, 0.0);
    ASSERT_LE(f.tangential_N, mu * f.normal_N * (1.0 + 1e-12)) << "step " << k;
    sliding += f.tangential_N >= mu * f.normal_N * (1.0 - 1e-9);
  }
  EXPECT_GT(sliding, 100);  // it did slide at the limit first (about 180 steps)
  const FrameState s = stateOf(sim);
  EXPECT_NEAR(s.velocity[0].x() / v0, 5.0 / 7.0, 0.01 * 5.0 / 7.0);
  // Rolling: the contact point is at rest, omega_y = v_x / r.
  EXPECT_NEAR(s.angularVelocity[0].y() * r / s.velocity[0].x(), 1.0, 0.01);
}

// A sphere at rest on the bottom of the drum turning at 8 rpm: the wall drags it, the slip
// at the contact point vanishes, then it rolls (spins with the drum's sense, omega_z > 0).
TEST(Friction, SphereOnBottomOfTurningDrumStopsSlippingAndRolls) {
  SimParams p = testParams();
  p.drum.rpm = 8.0;
  Simulation sim(p);
  const double r = 1e-3, R = p.drum.radius_m;
  const double delta = sphereMass(p, r) * 9.81 / p.contact.kn_Npm;
  sim.addParticle({0, -R + r - delta, 0}, r, Species::Big);
  const double wallSpeed = kRpm8_radps * R;
  auto slip = [&](const FrameState& s) {
    const Eigen::Vector3d x = s.position[0];
    const Eigen::Vector3d n = -Eigen::Vector3d(x.x(), x.y(), 0).normalized();
    const double d = r + std::hypot(x.x(), x.y()) - R;
    const Eigen::Vector3d lever = -(r - 0.5 * d) * n;
    const Eigen::Vector3d c = x + lever;
    const Eigen::Vector3d wall = Eigen::Vector3d(0, 0, kRpm8_radps).cross(c);
    return (s.velocity[0] + s.angularVelocity[0].cross(lever) - wall).norm();
  };
  ASSERT_TRUE(sim.step(1).ok());
  EXPECT_NEAR(slip(stateOf(sim)), wallSpeed, 0.05 * wallSpeed);  // slipping at the start
  // Slip ends after wallSpeed / (3.5 mu g) = 1.3 ms; then 0.3 s for the elastic ringing of
  // the tangential spring (damping ratio 0.034) to die down.
  ASSERT_TRUE(sim.step(15000).ok());
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(sim.step(50).ok());
    const FrameState s = stateOf(sim);
    EXPECT_LT(slip(s), 1e-2 * wallSpeed);
    // Rolling: spin of the drum's sense, the sphere's surface keeps pace with the wall.
    EXPECT_GT(s.angularVelocity[0].z(), 0.9 * wallSpeed / r);
    EXPECT_LT(std::hypot(s.position[0].x(), s.position[0].y()), R);
  }
}

// A sphere held between both faceplates (L < d) of the drum turning at 8 rpm is carried
// along Omega x c: the plates are one rigid body with the cylinder.
TEST(Faceplates, SphereBetweenPlatesIsCarriedAtOmegaCrossC) {
  SimParams p = testParams(0.05, 1.9e-3);
  p.big = {1.6e-3, 1.8e-3};
  p.small = {0.8e-3, 0.9e-3};
  p.drum.rpm = 8.0;
  p.integration.gravity_mps2 = 0.0;
  Simulation sim(p);
  const double x0 = 0.02;
  sim.addParticle({x0, 0, 0}, 1.0e-3, Species::Big);
  ASSERT_TRUE(sim.step(25000).ok());  // 0.5 s, 0.42 rad of drum rotation
  const FrameState s = stateOf(sim);
  const Eigen::Vector3d c = s.position[0];
  const Eigen::Vector3d expected = Eigen::Vector3d(0, 0, kRpm8_radps).cross(c);
  EXPECT_NEAR((s.velocity[0] - expected).norm() / expected.norm(), 0.0, 0.01);
  EXPECT_NEAR(c.norm(), x0, 0.01 * x0);  // on its circle
  const double angle = std::atan2(c.y(), c.x());
  EXPECT_NEAR(angle, sim.drumAngle_rad(), 0.02);  // turned with the drum, counter-clockwise
  // Both plates move alike at the two contact points, so the sphere does not roll: the plates
  // exert no torque about z either (no rolling or twisting resistance in the model).
  EXPECT_LT(s.angularVelocity[0].norm(), 0.01 * expected.norm() / 1.0e-3);
}

// Resting on one plate, the sphere is first pushed along Omega x c (here +y at x > 0) by
// either plate: the direction of the faceplate wall velocity.
TEST(Faceplates, EachPlatePushesAlongOmegaCrossC) {
  for (const double gz : {-9.81, 9.81}) {
    SimParams p = testParams();
    p.drum.rpm = 8.0;
    Simulation sim(p);
    SimulationAccess::setGravity(sim, {0, 0, gz});
    const double r = 1e-3, delta = sphereMass(p, r) * 9.81 / p.contact.kn_Npm;
    const double z = gz < 0 ? -0.5 * p.drum.length_m + r - delta : 0.5 * p.drum.length_m - r + delta;
    sim.addParticle({0.03, 0, z}, r, Species::Big);
    const int steps = 50;  // slipping lasts Omega x / (3.5 mu g) = 1.8 ms = 90 steps
    ASSERT_TRUE(sim.step(steps).ok());
    const FrameState s = stateOf(sim);
    EXPECT_GT(s.velocity[0].y(), 0.0) << "gravity z " << gz;
    EXPECT_LT(std::abs(s.velocity[0].x()), 1e-3 * s.velocity[0].y()) << "gravity z " << gz;
    // While it slips the friction force is mu m g (after the spring's first few steps), so
    // the sphere gains speed at mu g.
    EXPECT_NEAR(s.velocity[0].y() / (steps * p.integration.dt_s), p.material.muFaceplate * 9.81,
                0.1 * p.material.muFaceplate * 9.81);
  }
}

}  // namespace
}  // namespace drumseg
