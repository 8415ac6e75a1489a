#include "study/analysis/repose.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "study/analysis/series.h"
#include "tests/study/analysis/scenes.h"

namespace drumseg::analysis {
namespace {

constexpr double kR = 0.1;

// A packed bed: 60k bead centres uniform below a line at a known angle, diameters in
// [0.8, 2.0] mm (the paper's two species), inside the drum.
struct TiltedBed {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> d;
};
TiltedBed tiltedBed(double angle_deg, double offset_m, std::uint64_t seed) {
  TiltedBed bed;
  bed.xy = test::pointsBelowLine(60000, kR - 1e-3, angle_deg, offset_m, seed);
  std::mt19937_64 rng(seed + 11);
  std::uniform_real_distribution<double> dist(0.8e-3, 2.0e-3);
  for (std::size_t i = 0; i < bed.xy.size(); ++i) bed.d.push_back(dist(rng));
  return bed;
}

class ReposeAngles : public ::testing::TestWithParam<double> {};

TEST_P(ReposeAngles, TiltedSurfaceGivesItsAngle) {
  const double angle = GetParam();
  const TiltedBed bed = tiltedBed(angle, 0.004, 5);
  const ReposeResult r = reposeAngle(bed.xy, bed.d, kR);
  EXPECT_NEAR(r.angle_deg, angle, 0.5);
  EXPECT_GT(r.binsUsed, 20);
  // The line passes ~4 mm above the centre (plus the top half bead and the sampling gap).
  EXPECT_NEAR(r.distance_m, 0.004 * std::cos(angle * test::kPi / 180), 1.5e-3);
  EXPECT_LT(r.rmsResidual_m, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Angles, ReposeAngles, ::testing::Values(0.0, 20.0, 33.5, 45.0, -30.0));

TEST(Repose, AirborneBeadsAreIgnored) {
  TiltedBed bed = tiltedBed(34.5, 0.0, 9);
  const ReposeResult clean = reposeAngle(bed.xy, bed.d, kR);
  // 60 beads thrown 1-3 cm above the surface over the left part of the chord (~4 per column).
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(-0.06, 0.0), uh(0.01, 0.03);
  const double slope = std::tan(34.5 * test::kPi / 180);
  for (int k = 0; k < 60; ++k) {
    const double x = ux(rng);
    bed.xy.emplace_back(x, slope * x + uh(rng));
    bed.d.push_back(1.8e-3);
  }
  const ReposeResult r = reposeAngle(bed.xy, bed.d, kR);
  EXPECT_NEAR(r.angle_deg, 34.5, 0.5);
  EXPECT_NEAR(r.angle_deg, clean.angle_deg, 0.3);
}

TEST(Repose, EmptyFrameHasNoAngle) {
  const std::vector<Eigen::Vector2d> none;
  const std::vector<double> d;
  EXPECT_TRUE(std::isnan(reposeAngle(none, d, kR).angle_deg));
  EXPECT_THROW(reposeAngle(none, d, kR, {0.004, 1.5, 0.004, 6, 3}), std::invalid_argument);
}

TEST(Series, StatsAndSteadyState) {
  // x(t) = 0.3 exp(-t / 2) + 0.1: the band +/- 0.01 around ~0.1 is entered when
  // 0.3 exp(-t/2) <= 0.01 - (tail mean - 0.1); tail (last 25% of t in [0, 40]) mean - 0.1 is
  // ~1e-5, so t* = 2 ln(30) = 6.80 (to within the 0.1 sampling step).
  std::vector<double> t, x;
  for (int i = 0; i <= 400; ++i) {
    t.push_back(0.1 * i);
    x.push_back(0.3 * std::exp(-t.back() / 2) + 0.1);
  }
  const SteadyState s = steadyState(t, x, {0.25, 3.0, 0.01});
  ASSERT_TRUE(s.reached);
  EXPECT_NEAR(s.time, 2 * std::log(30.0), 0.1);
  EXPECT_NEAR(s.finalMean, 0.1, 1e-4);
  EXPECT_DOUBLE_EQ(s.band, 0.01);
  const SeriesStats st = seriesStats(std::vector<double>{1, 2, 3, NAN, 6});
  EXPECT_EQ(st.count, 4);
  EXPECT_DOUBLE_EQ(st.mean, 3.0);
  EXPECT_DOUBLE_EQ(st.stddev, std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(st.min, 1.0);
  EXPECT_DOUBLE_EQ(st.max, 6.0);
  // A series still drifting at its end never reaches a steady state.
  std::vector<double> ramp;
  for (int i = 0; i <= 400; ++i) ramp.push_back(i * i * 1e-4);
  EXPECT_FALSE(steadyState(t, ramp, {0.25, 0.0, 0.001}).reached);
  // A ramp down to 0.02 at t = 36 of 40: the last 25 % (t >= 30) has mean 0.0291, its band
  // +/- 0.01 is entered at t = 32.2, inside that tail: not seen to hold, no steady state.
  std::vector<double> late;
  for (double ti : t) late.push_back(ti < 36 ? 0.2 - 0.005 * ti : 0.02);
  EXPECT_FALSE(steadyState(t, late, {0.25, 0.0, 0.01}).reached);
  // The same step at 60 % of the run is a steady state from t = 24.
  for (int i = 0; i <= 400; ++i) late[i] = i < 240 ? 0.5 : 0.1;
  const SteadyState early = steadyState(t, late, {0.25, 0.0, 0.01});
  ASSERT_TRUE(early.reached);
  EXPECT_NEAR(early.time, 24.0, 1e-9);
}

}  // namespace
}  // namespace drumseg::analysis
