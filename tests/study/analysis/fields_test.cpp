#include "study/analysis/fields.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/study/analysis/scenes.h"

namespace drumseg::analysis {
namespace {

constexpr double kR = 0.1;
constexpr double kOmega = 8 * 2 * test::kPi / 60;  // 8 rpm, rad/s

std::vector<Eigen::Vector3d> to3d(const std::vector<Eigen::Vector2d>& xy, double z = 0) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& q : xy) p.emplace_back(q.x(), q.y(), z);
  return p;
}

// omega z x r
Eigen::Vector3d rigid(const Eigen::Vector3d& p) { return {-kOmega * p.y(), kOmega * p.x(), 0}; }

TEST(Fields, RigidRotationHasZeroTemperatureAndTheRigidField) {
  FieldAccumulator acc(kR, {0.005, 10, false});
  std::vector<std::vector<Eigen::Vector3d>> frames;
  for (int f = 0; f < 3; ++f) {
    frames.push_back(to3d(test::pointsBelowLine(30000, kR - 1e-3, 0.0, 0.0, 100 + f)));
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : frames.back()) v.push_back(rigid(p));
    acc.addFrame(frames.back(), v);
  }
  const VelocityField f = acc.result();
  EXPECT_EQ(f.frames, 3);
  EXPECT_EQ(f.nx, 40);
  int checked = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const std::size_t c = f.index(i, j);
      const Eigen::Vector2d x = f.cellCentre(i, j);
      // Cells wholly inside the bed only (~150 samples each).
      if (x.y() > -0.003 || x.norm() > kR - 0.006) continue;
      ASSERT_GT(f.samples[c], 80);
      EXPECT_NEAR(f.vx_mps[c], -kOmega * x.y(), 1e-12);
      EXPECT_NEAR(f.vy_mps[c], kOmega * x.x(), 1e-12);
      EXPECT_NEAR(f.temperature_m2ps2[c], 0.0, 1e-15);
      ++checked;
    }
  EXPECT_GT(checked, 500);
  // About the plain cell mean, a rigid rotation leaves the shear inside the cell:
  // T = omega^2 (var x + var y) n / (3 (n - 1)) from the cell's own samples.
  const int i = 20, j = 10;
  const Eigen::Vector2d centre = f.cellCentre(i, j);
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
  for (const auto& fr : frames)
    for (const auto& p : fr)
      if (std::abs(p.x() - centre.x()) < 0.0025 && std::abs(p.y() - centre.y()) < 0.0025) {
        n += 1;
        sx += p.x();
        sy += p.y();
        sxx += p.x() * p.x();
        syy += p.y() * p.y();
      }
  const double var = (sxx / n - sx * sx / n / n) + (syy / n - sy * sy / n / n);
  EXPECT_NEAR(f.temperatureCellMean_m2ps2[f.index(i, j)], kOmega * kOmega * var * n / (3 * (n - 1)),
              1e-15);
  EXPECT_GT(f.temperatureCellMean_m2ps2[f.index(i, j)], 1e-8);
  // Empty cells (above the bed) are NaN.
  EXPECT_TRUE(std::isnan(f.vx_mps[f.index(20, 35)]));
}

TEST(Fields, ThermalNoiseGivesItsTemperature) {
  // Rigid rotation plus Gaussian noise of sigma per component: T = sigma^2 (dim 3), and in the
  // in-plane variant also sigma^2.
  const double sigma = 0.01;
  FieldAccumulator acc3(kR, {0.01, 10, false}), acc2(kR, {0.01, 10, true});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int f = 0; f < 4; ++f) {
    const auto pos = to3d(test::pointsBelowLine(40000, kR - 1e-3, 0.0, 0.0, 200 + f));
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : pos) v.push_back(rigid(p) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    acc3.addFrame(pos, v);
    acc2.addFrame(pos, v);
  }
  const VelocityField f3 = acc3.result(), f2 = acc2.result();
  // Pool the full cells: each has ~n = 1000 samples, so a cell's estimate has a relative
  // error ~ sqrt(2 / (3n)) ~ 2.6%; the mean over >100 cells is good to well under 1%.
  double sum3 = 0, sum2 = 0;
  int cells = 0;
  for (std::size_t c = 0; c < f3.samples.size(); ++c) {
    if (f3.samples[c] < 800) continue;
    sum3 += f3.temperature_m2ps2[c];
    sum2 += f2.temperature_m2ps2[c];
    EXPECT_NEAR(f3.temperature_m2ps2[c], sigma * sigma, 0.1 * sigma * sigma);
    ++cells;
  }
  ASSERT_GT(cells, 100);
  EXPECT_NEAR(sum3 / cells, sigma * sigma, 0.01 * sigma * sigma);
  EXPECT_NEAR(sum2 / cells, sigma * sigma, 0.01 * sigma * sigma);
}

TEST(Profile, RigidRotationAlongTheNormalLine) {
  // Surface at 30 degrees; the passive bed alone (rigid rotation): u = -omega s exactly, T = 0.
  const double angle = 30.0;
  ProfileAccumulator acc(kR, {angle, 0.01, 0.002, 10, 0.5, false});
  for (int f = 0; f < 2; ++f) {
    const auto pos = to3d(test::pointsBelowLine(60000, kR - 1e-3, angle, 0.0, 300 + f));
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : pos) v.push_back(rigid(p));
    acc.addFrame(pos, v);
  }
  const VelocityProfile pr = acc.result();
  int checked = 0;
  for (std::size_t k = 0; k < pr.s_m.size(); ++k) {
    if (std::isnan(pr.alongSurface_mps[k]) || pr.s_m[k] > -0.002) continue;
    EXPECT_NEAR(pr.alongSurface_mps[k], -kOmega * pr.s_m[k], 1e-12);
    EXPECT_NEAR(pr.normal_mps[k], 0.0, 1e-12);
    EXPECT_NEAR(pr.temperature_m2ps2[k], 0.0, 1e-15);
    ++checked;
  }
  EXPECT_GT(checked, 40);
  // The bed fills the band up to the surface through the centre: s_surf ~ 0 (within a bin).
  EXPECT_NEAR(pr.surface_m, 0.0, 1e-3);
  // No flowing layer: u > 0 everywhere below the surface.
  EXPECT_TRUE(std::isnan(pr.activeLayerThickness_m));
}

TEST(Profile, ActiveLayerThicknessFromTheSignChange) {
  // Bed surface 10 mm above the centre, at 25 degrees. Velocity along the surface
  // u(s) = G (sZero - s), G = 5 1/s, sZero = -5 mm: flowing (u < 0) for s > -5 mm, so the
  // active layer is 15 mm thick. An affine field: the fit is exact, T = 0.
  const double angle = 25.0, a = angle * test::kPi / 180, G = 5.0, sZero = -0.005;
  const Eigen::Vector2d t(std::cos(a), std::sin(a)), nrm(-std::sin(a), std::cos(a));
  ProfileAccumulator acc(kR, {angle, 0.01, 0.002, 10, 0.5, true});
  const double offset = 0.010 / std::cos(a);  // line y = tan(a) x + offset is 10 mm from centre
  for (int f = 0; f < 3; ++f) {
    const auto pos = to3d(test::pointsBelowLine(60000, kR - 1e-3, angle, offset, 400 + f));
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : pos) {
      const double s = p.head<2>().dot(nrm);
      const Eigen::Vector2d vel = G * (sZero - s) * t;
      v.emplace_back(vel.x(), vel.y(), 0.0);
    }
    acc.addFrame(pos, v);
  }
  const VelocityProfile pr = acc.result();
  EXPECT_NEAR(pr.surface_m, 0.010, 1e-3);
  EXPECT_NEAR(pr.activeLayerBase_m, sZero, 1e-9);
  EXPECT_NEAR(pr.activeLayerThickness_m, 0.015, 1e-3);
  // A linear profile: the layer's shear rate is its slope G wherever the top bin lies.
  EXPECT_NEAR(pr.activeLayerShearRate_1ps, G, 1e-9);
}

TEST(Profile, NoisyFlowingLayerGivesThicknessAndTemperature) {
  // The same linear flow with Gaussian noise sigma = 2 mm/s per component (dim 3): the active
  // layer keeps its thickness, and its granular temperature is sigma^2.
  const double angle = 25.0, a = angle * test::kPi / 180, G = 5.0, sZero = -0.005, sigma = 2e-3;
  const Eigen::Vector2d t(std::cos(a), std::sin(a)), nrm(-std::sin(a), std::cos(a));
  ProfileAccumulator acc(kR, {angle, 0.01, 0.002, 10, 0.5, false});
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int f = 0; f < 4; ++f) {
    const auto pos = to3d(test::pointsBelowLine(60000, kR - 1e-3, angle, 0.010 / std::cos(a), 500 + f));
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : pos) {
      const Eigen::Vector2d vel = G * (sZero - p.head<2>().dot(nrm)) * t;
      v.emplace_back(vel.x() + noise(rng), vel.y() + noise(rng), noise(rng));
    }
    acc.addFrame(pos, v);
  }
  const VelocityProfile pr = acc.result();
  EXPECT_NEAR(pr.activeLayerBase_m, sZero, 2e-4);
  EXPECT_NEAR(pr.activeLayerThickness_m, 0.015, 1e-3);
  // ~7 bins of ~100 samples: the pooled estimate is good to a few percent.
  EXPECT_NEAR(pr.activeLayerTemperature_m2ps2, sigma * sigma, 0.1 * sigma * sigma);
  // The top bin's mean velocity (~100 samples of sigma) moves the slope by ~sigma/10 / 13 mm.
  EXPECT_NEAR(pr.activeLayerShearRate_1ps, G, 0.05 * G);
}

TEST(Fields, RejectsBadParameters) {
  EXPECT_THROW(FieldAccumulator(0.1, {0.0, 10, false}), std::invalid_argument);
  EXPECT_THROW(FieldAccumulator(0.1, {0.005, 2, false}), std::invalid_argument);
  EXPECT_THROW(ProfileAccumulator(0.1, {95.0}), std::invalid_argument);
  ProfileParams p;
  p.surfaceDensityFraction = 1.0;
  EXPECT_THROW(ProfileAccumulator(0.1, p), std::invalid_argument);
}

}  // namespace
}  // namespace drumseg::analysis
