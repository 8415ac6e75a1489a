// One 160k-bead frame through the per-frame analysis, timed and printed (no timed assertion:
// the machines differ). The issue asks for "well under a second".
#include <chrono>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "study/analysis/fields.h"
#include "study/analysis/mixing.h"
#include "study/analysis/petals.h"
#include "study/analysis/radial.h"
#include "study/analysis/repose.h"
#include "tests/study/analysis/scenes.h"

namespace drumseg::analysis {
namespace {

TEST(Timing, Frame160kPrintsTimes) {
  constexpr double R = 0.1, L = 0.01, omega = 2 * 2 * test::kPi / 60;
  constexpr int n = 160000;
  const auto xy = test::pointsBelowLine(n, R - 1e-3, 34.0, 0.0, 1);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 1e-3);
  std::vector<Eigen::Vector3d> pos(n), vel(n);
  std::vector<Eigen::Vector2d> xy2(n);
  std::vector<double> d(n);
  std::vector<std::uint8_t> small(n);
  for (int p = 0; p < n; ++p) {
    small[p] = u(rng) < 0.8;
    d[p] = small[p] ? 0.8e-3 + 0.1e-3 * u(rng) : 1.6e-3 + 0.4e-3 * u(rng);
    const double zMax = 0.5 * L - 0.5 * d[p];
    pos[p] = {xy[p].x(), xy[p].y(), -zMax + 2 * zMax * u(rng)};
    xy2[p] = xy[p];
    vel[p] = {-omega * xy[p].y() + noise(rng), omega * xy[p].x() + noise(rng), noise(rng)};
  }
  FieldAccumulator fields(R);
  ProfileAccumulator profile(R, {34.0});
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const auto t0 = Clock::now();
  const LayerMixing mix = bulkAndSurfaceMixing(pos, d, small, R, L, 0.85e-3, {}, {});
  const auto t1 = Clock::now();
  const ReposeResult rep = reposeAngle(xy2, d, R);
  const auto t2 = Clock::now();
  fields.addFrame(pos, vel);
  profile.addFrame(pos, vel);
  const auto t3 = Clock::now();
  const RadialSegregation rad = radialSegregation(xy2, d, small, R, 0.85e-3);
  const PetalResult pet = countPetals(xy2, d, small, R);
  const auto t4 = Clock::now();
  const VelocityField vf = fields.result();
  const VelocityProfile vp = profile.result();
  const auto t5 = Clock::now();
  std::printf(
      "[timing] %d beads: mixing bulk+surface %.1f ms, repose %.1f ms, fields+profile addFrame "
      "%.1f ms, radial+petals %.1f ms, field/profile result %.1f ms; total %.1f ms\n",
      n, ms(t0, t1), ms(t1, t2), ms(t2, t3), ms(t3, t4), ms(t4, t5), ms(t0, t5));
  // The numbers are real results of the frame (a random mix on a 34 degree slope).
  EXPECT_NEAR(rep.angle_deg, 34.0, 0.5);
  EXPECT_LT(mix.bulk.weightedLacey, 0.05);
  EXPECT_GT(mix.surfaceParticles, 0);
  EXPECT_NEAR(rad.coreSegregation, 0.0, 0.05);
  EXPECT_EQ(pet.coveredFraction < 1.0, true);
  EXPECT_EQ(vf.frames, 1);
  EXPECT_EQ(vp.frames, 1);
}

}  // namespace
}  // namespace drumseg::analysis
