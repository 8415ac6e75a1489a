#include "study/analysis/mixing.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/study/analysis/scenes.h"

namespace drumseg::analysis {
namespace {

using test::Bed;

constexpr double kR = 0.1;        // drum radius, m
constexpr double kDSmall = 0.85e-3;
constexpr double kDBig = 1.8e-3;

// Puts `count` particles of diameter d at the centre region of grid cell (i, j).
void fillCell(Bed& bed, double R, double h, int i, int j, int count, double d, bool small) {
  for (int k = 0; k < count; ++k) {
    const double fx = (k % 5 + 0.5) / 5.0, fy = (k / 5 % 5 + 0.5) / 5.0;
    bed.add({-R + (i + fx) * h, -R + (j + fy) * h}, d, small);
  }
}

TEST(Mixing, PureCheckerboardIsFullySegregated) {
  // Alternating pure cells of equal weight (16 small of d = 1 mm, or 2 big of d = 2 mm = 16
  // equivalents): abar = 1/2, every a_i is 0 or 1, so M = sqrt(abar (1 - abar)) = 0.5, and
  // s^2 = s0^2, so lacey = 0.
  const double R = 0.05, h = 0.01;
  Bed bed;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      if ((i + j) % 2 == 0) fillCell(bed, R, h, i, j, 16, 1e-3, true);
      else fillCell(bed, R, h, i, j, 2, 2e-3, false);
    }
  const MixingResult r = mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3, {h, 10.0});
  EXPECT_EQ(r.cellsUsed, 100);
  EXPECT_NEAR(r.smallFraction, 0.5, 1e-12);
  EXPECT_NEAR(r.weightedLacey, 0.5, 1e-12);
  EXPECT_NEAR(r.lacey, 0.0, 1e-12);
}

TEST(Mixing, UnevenCellsMatchHandComputation) {
  // Four cells, d_small = 1 mm (1 equivalent), d_big = 2 mm (8 equivalents), minOccupancy 10:
  //   A: 3 small + 1 big  N = 11, a = 3/11
  //   B: 20 small         N = 20, a = 1
  //   C: 2 big            N = 16, a = 0
  //   D: 5 small          N = 5  -> skipped (below 10)
  // Used N = 47, abar = 23/47.
  // M^2 = (11/47)(3/11 - 23/47)^2 + (20/47)(24/47)^2 + (16/47)(23/47)^2
  //     = 12544/(11*47^3) + (11520 + 8464)/47^3 = 232368/1142053.
  const double R = 0.05, h = 0.01;
  Bed bed;
  fillCell(bed, R, h, 2, 3, 3, 1e-3, true);
  fillCell(bed, R, h, 2, 3, 1, 2e-3, false);
  fillCell(bed, R, h, 7, 1, 20, 1e-3, true);
  fillCell(bed, R, h, 0, 9, 2, 2e-3, false);
  fillCell(bed, R, h, 5, 5, 5, 1e-3, true);
  const MixingResult r = mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3, {h, 10.0});
  EXPECT_EQ(r.cellsUsed, 3);
  EXPECT_NEAR(r.smallFraction, 23.0 / 47.0, 1e-12);
  EXPECT_NEAR(r.weightedLacey, std::sqrt(232368.0 / 1142053.0), 1e-12);
  EXPECT_NEAR(r.weightedLacey, 0.451071, 1e-6);
  // Classical: s^2 = mean over the 3 cells of (a_i - abar)^2, s0^2 = abar(1-abar) = 552/2209,
  // sR^2 = s0^2 / (47/3).
  const double s2 = (std::pow(112.0 / 517.0, 2) + std::pow(24.0 / 47.0, 2) +
                     std::pow(23.0 / 47.0, 2)) / 3.0;
  const double s02 = 552.0 / 2209.0;
  const double sR2 = s02 * 3.0 / 47.0;
  EXPECT_NEAR(r.lacey, (s02 - s2) / (s02 - sR2), 1e-12);
}

// A half-filled drum: small beads inside radius rCore, big outside (core segregation), or the
// reverse, or species drawn at random with the same overall volume fraction.
enum class Arrangement { Core, Reverse, Random };
Bed halfDrumBed(Arrangement arrangement, std::uint64_t seed) {
  // Points uniform in the lower half disc; the core is the inner half by area. Small beads
  // have less volume per point, so abar is not 1/2; the tests compare with sqrt(abar(1-abar)).
  const auto pts = test::pointsBelowLine(60000, kR - 1e-3, 0.0, 0.0, seed);
  const double rCore = kR * std::sqrt(0.5);  // equal areas inside and outside
  std::mt19937_64 rng(seed + 1);
  std::bernoulli_distribution coin(0.5);
  Bed bed;
  for (const auto& p : pts) {
    bool small = false;
    switch (arrangement) {
      case Arrangement::Core: small = p.norm() < rCore; break;
      case Arrangement::Reverse: small = p.norm() >= rCore; break;
      case Arrangement::Random: small = coin(rng); break;
    }
    bed.add(p, small ? kDSmall : kDBig, small);
  }
  return bed;
}

TEST(Mixing, SegregatedBedAndRandomMixGiveTheExtremes) {
  const MixingGrid grid{0.01, 10.0};
  const Bed core = halfDrumBed(Arrangement::Core, 7);
  const Bed mixed = halfDrumBed(Arrangement::Random, 7);
  const MixingResult seg = mixingIndex(core.xy, core.diameter_m, core.isSmall, kR, kDSmall, grid);
  const MixingResult mix =
      mixingIndex(mixed.xy, mixed.diameter_m, mixed.isSmall, kR, kDSmall, grid);
  const double segMax = std::sqrt(seg.smallFraction * (1 - seg.smallFraction));
  // Only the cells cut by the core boundary are mixed: M close to its maximum, lacey near 0.
  EXPECT_GT(seg.weightedLacey, 0.9 * segMax);
  EXPECT_LE(seg.weightedLacey, segMax + 1e-12);
  EXPECT_LT(seg.lacey, 0.15);
  // Random species: a_i fluctuates only by counting noise, ~sqrt(abar(1-abar)/n) with n ~ 1e3
  // equivalents per cell; lacey ~ 1.
  EXPECT_LT(mix.weightedLacey, 0.05);
  EXPECT_NEAR(mix.lacey, 1.0, 0.1);
  EXPECT_GT(seg.cellsUsed, 100);
}

TEST(Mixing, FrontLayerSelection) {
  // L = 10 mm: front plate at z = 5 mm. d = 2 mm touching: z = 4 mm; 0.05 mm away: z = 3.95 mm.
  const std::vector<Eigen::Vector3d> pos = {
      {0, -0.05, 0.004}, {0, -0.05, 0.00395}, {0, -0.05, 0.0038}, {0, -0.05, -0.004}};
  const std::vector<double> d = {2e-3, 2e-3, 2e-3, 2e-3};
  const auto mask = frontLayerMask(pos, d, 0.01, {1e-4});
  EXPECT_EQ(mask, (std::vector<std::uint8_t>{1, 1, 0, 0}));
  const auto strict = frontLayerMask(pos, d, 0.01, {1e-5});
  EXPECT_EQ(strict, (std::vector<std::uint8_t>{1, 0, 0, 0}));
}

TEST(Mixing, BulkAndSurfaceUseTheirOwnParticles) {
  // Bulk: a random mix. Front layer: only the particles with x < 0 small, the rest big: the
  // front layer is segregated while the bulk is mixed.
  const Bed mixed = halfDrumBed(Arrangement::Random, 3);
  std::vector<Eigen::Vector3d> pos;
  std::vector<std::uint8_t> small;
  for (std::size_t p = 0; p < mixed.xy.size(); ++p) {
    const bool front = p % 3 == 0;
    const double z = front ? 0.005 - 0.5 * mixed.diameter_m[p] : 0.0;
    pos.emplace_back(mixed.xy[p].x(), mixed.xy[p].y(), z);
    small.push_back(front ? (mixed.xy[p].x() < 0 ? 1 : 0) : mixed.isSmall[p]);
  }
  const LayerMixing lm = bulkAndSurfaceMixing(pos, mixed.diameter_m, small, kR, 0.01, kDSmall,
                                              {0.01, 10.0}, {1e-4});
  EXPECT_NEAR(lm.surfaceParticles, static_cast<int>(mixed.xy.size() + 2) / 3, 1);
  const double sMax = std::sqrt(lm.surface.smallFraction * (1 - lm.surface.smallFraction));
  EXPECT_GT(lm.surface.weightedLacey, 0.9 * sMax);
  EXPECT_LT(lm.bulk.weightedLacey, lm.surface.weightedLacey);
}

TEST(Mixing, RejectsBadInput) {
  Bed bed;
  bed.add({0.0, -0.05}, 1e-3, true);
  EXPECT_THROW(mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, -0.1, 1e-3, {}),
               std::invalid_argument);
  EXPECT_THROW(mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 0.0, {}),
               std::invalid_argument);
  EXPECT_THROW(mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {0.0, 10.0}),
               std::invalid_argument);
  // 1e-12 m cells would be 2e11 across: the cell count overflowed an int.
  try {
    mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {1e-12, 10.0});
    FAIL() << "a 1e-12 m cell was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cellSize_m = 1e-12, allowed range [4.8828125e-05, 0.2]"),
              std::string::npos) << e.what();
  }
  bed.add({0.2, 0.0}, 1e-3, true);  // outside the drum
  try {
    mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {});
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1"), std::string::npos) << e.what();
  }
  std::vector<double> shortD = {1e-3};
  EXPECT_THROW(mixingIndex(bed.xy, shortD, bed.isSmall, 0.1, 1e-3, {}), std::invalid_argument);
  // No used cell: zeros and an undefined classical index.
  Bed one;
  one.add({0.0, -0.05}, 1e-3, true);
  const MixingResult r = mixingIndex(one.xy, one.diameter_m, one.isSmall, 0.1, 1e-3, {});
  EXPECT_EQ(r.cellsUsed, 0);
  EXPECT_TRUE(std::isnan(r.lacey));
}

}  // namespace
}  // namespace drumseg::analysis
