// Rolling resistance (engine/rolling_resistance.h, with_rolling.h) against closed forms:
//  - cdt: a sphere rolling on a flat wall at v0 stops after v0^2 / (2 a), a = (5/7) mu_r g
//    (I a / r = -F r - M, m a = F, M = mu_r r m g, I = 2/5 m r^2);
//  - epsd2: on an incline of slope tan(theta) < mu_r a sphere stays at rest (the spring holds
//    the couple m g sin(theta) r); above it, it rolls with a = (5/7) g (sin(theta) - mu_r cos(theta));
//  - the couple never exceeds mu_r R* |F_n| (both models, pair and wall);
//  - the energy the couple dissipates equals its work, integral of -mu_r |F_n| |v_r| dt;
//  - swapping i and j gives the same couple and the same trajectory; the same bits on 1-5
//    threads and across a checkpoint restore with rolling history live; the dt rule's
//    rolling-spring period; a checkpoint of another history layout refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "engine/linear_law.h"
#include "engine/rolling_resistance.h"
#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "engine/with_rolling.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::sameBits;
using testing::sphereMass;
using testing::stateOf;
using testing::testParams;

constexpr double kG = 9.81;

SimParams rollingParams(const char* model, double muRoll) {
  SimParams p = testParams();
  p.contact.rolling.model = model;
  p.material.rollingParticle = p.material.rollingCylinder = p.material.rollingFaceplate = muRoll;
  return p;
}

// A sphere resting on the back faceplate (gravity g_mps2, mostly -z), rolling along +x at v0
// without slip (omega_y = v0 / r).
std::int64_t rollingSphere(Simulation& sim, const Eigen::Vector3d& g_mps2, double r, double v0, double x0 = 0.0) {
  SimulationAccess::setGravity(sim, g_mps2);
  const SimParams& p = sim.params();
  const double delta = sphereMass(p, r) * -g_mps2.z() / p.contact.kn_Npm;
  const std::int64_t id = sim.addParticle({x0, 0, -0.5 * p.drum.length_m + r - delta}, r, Species::Big, {v0, 0, 0});
  SimulationAccess::setAngularVelocity(sim, id, {0, v0 / r, 0});
  return id;
}

TEST(RollingResistance, CdtStopsARollingSphereAfterV0SquaredOverTwoA) {
  const double muRoll = 0.1, r = 1e-3, v0 = 0.05;
  Simulation sim(rollingParams("cdt", muRoll));
  rollingSphere(sim, {0, 0, -kG}, r, v0);
  const double a = 5.0 / 7.0 * muRoll * kG;  // 0.70 m/s^2: 71 ms, 1.78 mm
  double x = 0.0;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_TRUE(sim.step(1).ok());
    const FrameState s = stateOf(sim);
    if (s.velocity[0].x() <= 0.0) break;
    x = s.position[0].x();
  }
  EXPECT_NEAR(x / (v0 * v0 / (2.0 * a)), 1.0, 0.01);
}

// The sphere on the back plate with gravity tilted by theta about y: an incline along +x.
double rollingSpeedOnIncline(double tanTheta, double muRoll, double seconds, double& displacement) {
  Simulation sim(rollingParams("epsd2", muRoll));
  const double theta = std::atan(tanTheta);
  rollingSphere(sim, {kG * std::sin(theta), 0, -kG * std::cos(theta)}, 1e-3, 0.0, -0.02);
  const double x0 = stateOf(sim).position[0].x();
  EXPECT_TRUE(sim.step(static_cast<std::int64_t>(seconds / sim.params().integration.dt_s)).ok());
  const FrameState s = stateOf(sim);
  displacement = s.position[0].x() - x0;
  return s.velocity[0].x();
}

TEST(RollingResistance, Epsd2HoldsASphereOnAnInclineBelowMuRAndRollsAbove) {
  const double muRoll = 0.1, seconds = 0.5;
  double dx = 0;
  // Below: the spring holds the couple; the sphere creeps by the springs' deflection only
  // (m g sin(theta) / k_t = 0.4 um for each of the two springs).
  const double vBelow = rollingSpeedOnIncline(0.8 * muRoll, muRoll, seconds, dx);
  EXPECT_LT(std::abs(vBelow), 1e-4);
  EXPECT_LT(std::abs(dx), 5e-6);
  // Above: the couple is capped at mu_r r |F_n|, v = (5/7) g (sin - mu_r cos) t (0.07 m/s).
  const double tanTheta = 1.2 * muRoll, theta = std::atan(tanTheta);
  const double vAbove = rollingSpeedOnIncline(tanTheta, muRoll, seconds, dx);
  const double expected = 5.0 / 7.0 * kG * (std::sin(theta) - muRoll * std::cos(theta)) * seconds;
  EXPECT_NEAR(vAbove / expected, 1.0, 0.02);
  // Without rolling resistance the same incline gives (5/7) g sin(theta) t, 6x more.
  EXPECT_GT(vAbove, 0.0);
}

// Random contacts through the composed law: |M| <= mu_r R* |F_n| always, and |M| = the limit
// when cdt rolls or epsd2's spring is on the cap.
template <class Rolling>
void checkCoupleBound() {
  using Law = WithRolling<LinearFixedLaw, Rolling>;
  SimParams p = rollingParams(Rolling::kName, 0.3);
  const auto c = Law::coefficients(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int atLimit = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Vector3d n(u(rng), u(rng), u(rng));
    n.normalize();
    ContactPoint pt{};
    pt.delta = 1e-6 * (1.5 + u(rng));
    pt.nx = n.x(), pt.ny = n.y(), pt.nz = n.z();
    pt.vn = 0.01 * u(rng);
    const Eigen::Vector3d vt = Eigen::Vector3d(u(rng), u(rng), u(rng)).cross(n) * 0.01;
    pt.vtx = vt.x(), pt.vty = vt.y(), pt.vtz = vt.z();
    pt.mu = 0.4;
    pt.dt = 2e-5;
    pt.wx = 50 * u(rng), pt.wy = 50 * u(rng), pt.wz = 50 * u(rng);
    pt.rStar = 0.5e-3 * (1.2 + u(rng));
    pt.muRoll = p.material.rollingParticle;
    typename Law::History h{};
    for (int step = 0; step < 20; ++step) {  // the spring loads over the steps
      ContactForce f{};
      Law::pair(c, std::sqrt(1e-6), 0.5e-3, 0.5e-3, pt, h, f);
      const double m = std::sqrt(f.mx * f.mx + f.my * f.my + f.mz * f.mz);
      const double limit = pt.muRoll * pt.rStar * std::abs(f.normal);
      ASSERT_LE(m, limit * (1.0 + 1e-12)) << trial << " " << step;
      atLimit += m >= limit * (1.0 - 1e-9) && limit > 0.0;
    }
  }
  EXPECT_GT(atLimit, 1000);
}

TEST(RollingResistance, CoupleNeverExceedsMuRRStarFn) {
  checkCoupleBound<Epsd2Rolling>();
  checkCoupleBound<CdtRolling>();
}

// A sphere rolling to rest under cdt with no other loss (restitution 1: no dashpots; it rolls
// without sliding): the energy lost equals the couple's work, -mu_r |F_n| |v_r| per second,
// v_r = r |w x n| (n = +z at the back plate, the drum at rest).
TEST(RollingResistance, EnergyLostEqualsTheCouplesWork) {
  SimParams p = rollingParams("cdt", 0.1);
  p.material.restitution = 1.0;
  Simulation sim(p);
  SimulationAccess::recordWallForces(sim, true);
  const double r = 1e-3;
  const std::int64_t id = rollingSphere(sim, {0, 0, -kG}, r, 0.05);
  auto energy = [&] { return sim.kineticEnergy_J() + sim.potentialEnergy_J(); };
  const double e0 = energy(), kinetic0 = sim.kineticEnergy_J();
  double work = 0.0;
  for (int k = 0; k < 3000; ++k) {  // 60 ms of the 71 ms it rolls
    const FrameState before = stateOf(sim);
    ASSERT_TRUE(sim.step(1).ok());
    const FrameState after = stateOf(sim);
    const double fn = SimulationAccess::lastWallForce(sim, id, Wall::Back).normal_N;
    const Eigen::Vector3d w = 0.5 * (before.angularVelocity[0] + after.angularVelocity[0]);
    work -= p.material.rollingFaceplate * fn * r * w.cross(Eigen::Vector3d::UnitZ()).norm() * p.integration.dt_s;
  }
  const double lost = energy() - e0;
  EXPECT_LT(lost, -0.9 * kinetic0);  // 1 - (11/71)^2 = 98 % of it is gone
  EXPECT_NEAR(lost / work, 1.0, 0.01);
}

// An oblique collision of two spinning spheres without gravity, inside one cell of the
// neighbour grid (x, y, z = 0 is the middle of a cell of this drum), so that the internal
// order follows the order they were added in: added the other way round, the law sees i and j
// swapped. The trajectories are the same bits.
FrameState twoSpheres(bool swapped, const char* rolling) {
  Simulation sim(rollingParams(rolling, 0.2));
  SimulationAccess::setGravity(sim, {0, 0, 0});
  const double ra = 1e-3, rb = 0.45e-3;
  const Eigen::Vector3d a(-0.9e-3, 0.0, 0.0), b(-0.9e-3 + 1.4e-3, 0.3e-3, 0.0);  // 1.43 mm apart
  auto add = [&](const Eigen::Vector3d& x, double r, Species s, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
    const std::int64_t id = sim.addParticle(x, r, s, v);
    SimulationAccess::setAngularVelocity(sim, id, w);
  };
  auto addA = [&] { add(a, ra, Species::Big, {0.05, 0, 0}, {0, 0, 300}); };
  auto addB = [&] { add(b, rb, Species::Small, {-0.05, 0, 0.01}, {50, 0, -600}); };
  if (!swapped) addA(), addB();
  else addB(), addA();
  EXPECT_TRUE(sim.step(200).ok());
  FrameState s = stateOf(sim);
  if (swapped) {  // back to the first order of ids
    std::swap(s.position[0], s.position[1]);
    std::swap(s.velocity[0], s.velocity[1]);
    std::swap(s.angularVelocity[0], s.angularVelocity[1]);
  }
  return s;
}

TEST(RollingResistance, SwappingIAndJGivesTheSameTrajectory) {
  for (const char* rolling : {"epsd2", "cdt"}) {
    const FrameState a = twoSpheres(false, rolling), b = twoSpheres(true, rolling);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(a.position[k], b.position[k]) << rolling << " " << k;
      EXPECT_EQ(a.velocity[k], b.velocity[k]) << rolling << " " << k;
      EXPECT_EQ(a.angularVelocity[k], b.angularVelocity[k]) << rolling << " " << k;
    }
    // The collision happened and the couple acted: the spins changed.
    EXPECT_LT(a.angularVelocity[0].z(), 300.0 - 1.0) << rolling;
  }
}

// The determinism tests' scene with rolling resistance at every contact.
Simulation beads(int threads) {
  SimParams p = testParams(0.012, 0.005);
  p.drum.rpm = 30.0;
  p.integration.threads = threads;
  p.contact.rolling.model = "epsd2";
  p.material.rollingParticle = 0.1;
  p.material.rollingCylinder = 0.2;
  p.material.rollingFaceplate = 0.05;
  Simulation sim(p);
  testing::dropBeads(sim, 11, 400, 0.011, [](std::size_t k) { return k % 3 ? 0.43e-3 : 0.9e-3; });
  return sim;
}

TEST(RollingResistance, SameBitsOnOneToFiveThreadsAndAcrossARestore) {
  Simulation one = beads(1);
  ASSERT_TRUE(one.step(1500).ok());
  const std::vector<std::uint8_t> bytes = one.checkpoint();
  ASSERT_TRUE(one.step(1500).ok());
  for (int threads = 2; threads <= 5; ++threads) {
    Simulation t = beads(threads);
    ASSERT_TRUE(t.step(3000).ok());
    EXPECT_TRUE(sameBits(stateOf(one), stateOf(t))) << threads << " threads";
  }
  Simulation resumed(one.params());
  resumed.restore(bytes);
  ASSERT_TRUE(resumed.step(1500).ok());
  EXPECT_TRUE(sameBits(stateOf(one), stateOf(resumed)));
  EXPECT_EQ(one.checkpoint(), resumed.checkpoint());
  // The rolling made a difference: the same scene without it is elsewhere.
  SimParams none = one.params();
  none.contact.rolling.model = "none";
  Simulation plain(none);
  testing::dropBeads(plain, 11, 400, 0.011, [](std::size_t k) { return k % 3 ? 0.43e-3 : 0.9e-3; });
  ASSERT_TRUE(plain.step(3000).ok());
  EXPECT_FALSE(sameBits(stateOf(one), stateOf(plain)));
}

TEST(RollingResistance, TimeStepRuleHasTheRollingSpringPeriod) {
  SimParams p = rollingParams("epsd2", 0.1);
  // The shortest: a small bead against a wall, pi sqrt(I / (k_t r^2)) = pi sqrt(0.4 m / k_t).
  const double ms = sphereMass(p, 0.5 * p.small.dMin_m);
  EXPECT_NEAR(collisionPeriodsOf(p).rollingSpring_s / (std::numbers::pi * std::sqrt(0.4 * ms / p.contact.kt_Npm)), 1.0,
              1e-12);
  // The linear law's damped collision periods grow as sqrt(pi^2 + ln^2(1/e)); the undamped
  // rolling spring's does not, so at a low restitution it is the shortest and the rule bites
  // (e = 1e-4: small-wall tangential 5.2 sqrt(m/kt), rolling 2.0 sqrt(m/kt)).
  p.material.restitution = 1e-4;
  const CollisionPeriods c = collisionPeriodsOf(p);
  ASSERT_LT(c.rollingSpring_s, c.smallWallTangential_s);
  ASSERT_EQ(c.smallest_s(), c.rollingSpring_s);
  p.integration.dt_s = 0.09 * c.rollingSpring_s;
  EXPECT_NO_THROW(p.validate());
  p.integration.dt_s = 0.11 * c.rollingSpring_s;
  try {
    p.validate();
    ADD_FAILURE() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "integration.dt_s");
    EXPECT_NE(std::string(e.what()).find("rolling-spring period"), std::string::npos) << e.what();
  }
  // cdt has no spring: no such period.
  EXPECT_TRUE(std::isinf(collisionPeriodsOf(rollingParams("cdt", 0.1)).rollingSpring_s));
}

TEST(RollingResistance, UnknownRollingModelAndOtherLayoutsAreRefusedByName) {
  SimParams p = rollingParams("spin", 0.1);
  try {
    p.validate();
    ADD_FAILURE() << "accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "contact.rolling.model");
    EXPECT_NE(std::string(e.what()).find("none, epsd2, cdt"), std::string::npos) << e.what();
  }
  // A checkpoint without rolling history does not restore into a run with it, nor back.
  Simulation plain(testParams());
  plain.addParticle({0, 0, 0}, 1e-3, Species::Big);
  Simulation rolling(rollingParams("epsd2", 0.1));
  try {
    rolling.restore(plain.checkpoint());
    ADD_FAILURE() << "restored";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("'linear' (3 history values per contact), this one has 'linear+epsd2' (6)"),
              std::string::npos)
        << e.what();
  }
  rolling.addParticle({0, 0, 0}, 1e-3, Species::Big);
  EXPECT_THROW(plain.restore(rolling.checkpoint()), std::invalid_argument);
}

}  // namespace
}  // namespace drumseg
