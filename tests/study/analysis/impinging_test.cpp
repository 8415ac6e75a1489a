#include "study/analysis/impinging.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace drumseg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A 4 x 4 grid of 5 mm cells over a drum of radius 10 mm; the four corner cells' centres lie
// outside the drum (|(7.5, 7.5) mm| = 10.6 mm). Every cell starts empty.
VelocityField emptyGrid() {
  VelocityField f;
  f.nx = f.ny = 4;
  f.cellSize_m = 0.005;
  f.x0_m = f.y0_m = -0.01;
  f.frames = 10;
  const std::size_t n = 16;
  f.vx_mps.assign(n, kNaN);
  f.vy_mps.assign(n, kNaN);
  f.temperature_m2ps2.assign(n, kNaN);
  f.temperatureCellMean_m2ps2.assign(n, kNaN);
  f.samples.assign(n, 0);
  return f;
}

void setCell(VelocityField& f, int i, int j, double vx, double T, long samples) {
  const std::size_t k = f.index(i, j);
  f.vx_mps[k] = vx;
  f.vy_mps[k] = 0;
  f.temperature_m2ps2[k] = T;
  f.samples[k] = samples;
}

TEST(Impinging, OnlyHotCellsWhoseFluctuationsOutweighTheMeanFlowCount) {
  const double reference = 1e-3;  // the active layer's mean temperature, m^2/s^2
  VelocityField f = emptyGrid();
  setCell(f, 1, 1, 0.05, 1e-2, 40);  // impact: 3 T = 0.03 > 0.0025 = |v|^2, T = 10 x reference
  setCell(f, 2, 1, 1.0, 1e-2, 100);  // a fast stream as hot: 3 T = 0.03 < 1
  setCell(f, 1, 2, 0.0, 5e-4, 100);  // randomised but colder than the layer
  setCell(f, 2, 2, 0.02, 0.0, 100);  // the rotating bed
  setCell(f, 0, 0, 0.0, 1.0, 100);   // hot and still, but its centre is outside the drum
  const ImpingingArea a = impingingArea(f, reference, 0.01);
  EXPECT_EQ(a.occupiedCells, 4);
  EXPECT_EQ(a.cells, 1);
  EXPECT_DOUBLE_EQ(a.areaFraction, 0.25);
  EXPECT_DOUBLE_EQ(a.relativeDensity, 0.4);  // 40 samples against the median 100 of the four
  EXPECT_DOUBLE_EQ(a.hottestContrast, 10.0);
}

TEST(Impinging, ADenseFlowHasNoneAndNoReferenceGivesNaN) {
  VelocityField f = emptyGrid();
  for (int i = 1; i <= 2; ++i) setCell(f, i, 1, 0.3, 1e-3, 100);  // flowing layer at its mean T
  const ImpingingArea a = impingingArea(f, 1e-3, 0.01);
  EXPECT_EQ(a.cells, 0);
  EXPECT_DOUBLE_EQ(a.areaFraction, 0.0);
  EXPECT_TRUE(std::isnan(a.relativeDensity));
  EXPECT_TRUE(std::isnan(impingingArea(f, kNaN, 0.01).areaFraction));
  EXPECT_TRUE(std::isnan(impingingArea(f, 0.0, 0.01).areaFraction));
  EXPECT_THROW(impingingArea(f, 1e-3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace drumseg::analysis
