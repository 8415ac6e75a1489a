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
  // Named as the study names it (was "dSmallRef_m = 0").
  try {
    mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 0.0, {});
    FAIL() << "a reference diameter of 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "mixingIndex: the mean small-bead diameter (m, between beads.small.d_min_m and "
                                     "beads.small.d_max_m) = 0, must be finite and > 0");
  }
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
  // No used cell: every index undefined (was M = 0, "perfectly mixed").
  Bed one;
  one.add({0.0, -0.05}, 1e-3, true);
  const MixingResult r = mixingIndex(one.xy, one.diameter_m, one.isSmall, 0.1, 1e-3, {});
  EXPECT_EQ(r.cellsUsed, 0);
  EXPECT_TRUE(std::isnan(r.lacey));
  EXPECT_TRUE(std::isnan(r.weightedLacey));
  EXPECT_TRUE(std::isnan(r.smallFraction));
  const GridMixing g = mixingOverOffsets(one.xy, one.diameter_m, one.isSmall, 0.1, 1e-3, {});
  EXPECT_TRUE(std::isnan(g.mean));
  EXPECT_TRUE(std::isnan(g.spread));
}

// A deterministic bed (no library distribution, whose output is implementation-defined):
// additive-recurrence points in the lower half disc of kR, small inside r < 0.06 m, every 7th
// particle flipped.
Bed recurrenceBed() {
  Bed bed;
  const double a1 = 0.75487766624669276, a2 = 0.56984029099805327;  // the R2 sequence
  for (int k = 0; bed.xy.size() < 20000; ++k) {
    const double u = std::fmod(0.5 + a1 * k, 1.0), v = std::fmod(0.5 + a2 * k, 1.0);
    const Eigen::Vector2d p((2 * u - 1) * (kR - 1e-3), -v * (kR - 1e-3));
    if (p.norm() > kR - 1e-3) continue;
    bool small = p.norm() < 0.06;
    if (k % 7 == 0) small = !small;
    bed.add(p, small ? kDSmall : kDBig, small);
  }
  return bed;
}

TEST(Mixing, ZeroOffsetIsTheEarlierResultBitForBit) {
  // The numbers the grid without offsets gave before offsets existed (golden and end-to-end
  // results depend on them), as hex floats.
  const Bed bed = recurrenceBed();
  const MixingGrid grid{0.004, 10.0};
  const MixingResult r = mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, kR, kDSmall, grid);
  EXPECT_EQ(r.weightedLacey, 0x1.5c4e4fef11724p-3);
  EXPECT_EQ(r.lacey, -0x1.416dea35c93a3p+0);
  EXPECT_EQ(r.smallFraction, 0x1.15a41d27e0f52p-4);
  EXPECT_EQ(r.cellsUsed, 996);
  // The same from the set of offsets, whose first is the paper's grid.
  const GridMixing g = mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, kR, kDSmall, grid);
  ASSERT_EQ(g.results.size(), 4u);
  EXPECT_EQ(g.results[0].weightedLacey, r.weightedLacey);
  EXPECT_EQ(g.results[0].lacey, r.lacey);
  EXPECT_EQ(g.results[0].cellsUsed, r.cellsUsed);
  // Each result of the set is mixingIndex() with that offset.
  for (std::size_t k = 0; k < g.offsets.size(); ++k) {
    MixingGrid shifted = grid;
    shifted.offsetX_m = g.offsets[k].x_m;
    shifted.offsetY_m = g.offsets[k].y_m;
    const MixingResult one =
        mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, kR, kDSmall, shifted);
    EXPECT_EQ(g.results[k].weightedLacey, one.weightedLacey) << k;
    EXPECT_EQ(g.results[k].cellsUsed, one.cellsUsed) << k;
  }
}

// Cell (i, j) of the paper's grid of side h filled pure, with 16 equivalent small particles
// spread evenly over its four quadrants: 16 small of d = 1 mm on a 4 x 4 lattice, or 4 big of
// d = 4^(1/3) mm (4 equivalents each) one per quadrant.
void fillPureCell(Bed& bed, double R, double h, int i, int j, bool small) {
  if (small) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        bed.add({-R + (i + 0.125 + 0.25 * a) * h, -R + (j + 0.125 + 0.25 * b) * h}, 1e-3, true);
  } else {
    const double d = std::cbrt(4.0) * 1e-3;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        bed.add({-R + (i + 0.25 + 0.5 * a) * h, -R + (j + 0.25 + 0.5 * b) * h}, d, false);
  }
}

TEST(Mixing, HalfCellShiftsOfACheckerboardMatchHandComputation) {
  // A 4 x 4 checkerboard of pure cells (paper-grid cells i, j = 2..5, small where i + j is
  // even), 16 equivalents per cell, minOccupancy 3:
  //   (0, 0): 16 pure cells, abar = 1/2: M = sqrt(1/4) = 1/2.
  //   (h, 0): each shifted cell takes the right half of one column and the left half of the
  //           next: 12 interior cells half/half (N = 16, a = 1/2), 8 edge cells pure (N = 8),
  //           half of them small: N = 256, abar = 1/2, M^2 = (64/256)(1/4) = 1/16, M = 1/4.
  //   (0, h): the same by symmetry, M = 1/4.
  //   (h, h): 9 interior cells of 4 quadrants (2 small, 2 big), 12 edge cells of 2 quadrants
  //           (one of each), all a = 1/2; 4 corner cells of one pure quadrant (N = 4), 2 small:
  //           N = 256, M^2 = (16/256)(1/4) = 1/64, M = 1/8.
  // Mean (1/2 + 1/4 + 1/4 + 1/8) / 4 = 9/32, spread 1/2 - 1/8 = 3/8.
  const double R = 0.05, h = 0.01;
  Bed bed;
  for (int j = 2; j <= 5; ++j)
    for (int i = 2; i <= 5; ++i) fillPureCell(bed, R, h, i, j, (i + j) % 2 == 0);
  const MixingGrid grid{h, 3.0};
  const std::vector<GridOffset> offsets = gridOffsets(h, 4);
  const GridMixing g = mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3, grid,
                                         offsets);
  ASSERT_EQ(g.results.size(), 4u);
  EXPECT_EQ(g.results[0].cellsUsed, 16);
  EXPECT_NEAR(g.results[0].weightedLacey, 0.5, 1e-12);
  EXPECT_EQ(g.results[1].cellsUsed, 20);
  EXPECT_NEAR(g.results[1].weightedLacey, 0.25, 1e-12);
  EXPECT_EQ(g.results[2].cellsUsed, 20);
  EXPECT_NEAR(g.results[2].weightedLacey, 0.25, 1e-12);
  EXPECT_EQ(g.results[3].cellsUsed, 25);
  EXPECT_NEAR(g.results[3].weightedLacey, 0.125, 1e-12);
  for (const MixingResult& r : g.results) EXPECT_NEAR(r.smallFraction, 0.5, 1e-12);
  EXPECT_NEAR(g.mean, 9.0 / 32.0, 1e-12);
  EXPECT_NEAR(g.spread, 3.0 / 8.0, 1e-12);
  // The default set is this one.
  const GridMixing d = mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3, grid);
  EXPECT_EQ(d.mean, g.mean);
  EXPECT_EQ(d.spread, g.spread);
  // minOccupancy 10 drops the half and quarter cells at the edges: every shifted grid then sees
  // only half/half cells, M = 0 (classical Lacey (1/4) / (1/4 - 1/64) = 16/15).
  const GridMixing strict = mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3,
                                              {h, 10.0}, offsets);
  EXPECT_NEAR(strict.results[0].weightedLacey, 0.5, 1e-12);
  for (int k = 1; k < 4; ++k) {
    EXPECT_NEAR(strict.results[k].weightedLacey, 0.0, 1e-12) << k;
    EXPECT_NEAR(strict.results[k].lacey, 16.0 / 15.0, 1e-12) << k;
  }
  EXPECT_NEAR(strict.mean, 0.125, 1e-12);
  EXPECT_NEAR(strict.spread, 0.5, 1e-12);
}

TEST(Mixing, OffsetSetsAreThePaperGridAndItsShifts) {
  const double h = 0.004;
  const auto one = gridOffsets(h, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].x_m, 0.0);
  EXPECT_EQ(one[0].y_m, 0.0);
  const auto four = gridOffsets(h);
  ASSERT_EQ(four.size(), 4u);
  const double expect4[4][2] = {{0, 0}, {0.002, 0}, {0, 0.002}, {0.002, 0.002}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(four[k].x_m, expect4[k][0]) << k;
    EXPECT_EQ(four[k].y_m, expect4[k][1]) << k;
  }
  const auto sixteen = gridOffsets(h, 16);
  ASSERT_EQ(sixteen.size(), 16u);
  for (int k = 0; k < 16; ++k) {
    EXPECT_EQ(sixteen[k].x_m, (k % 4) * 0.001) << k;
    EXPECT_EQ(sixteen[k].y_m, (k / 4) * 0.001) << k;
  }
  try {
    gridOffsets(h, 3);
    FAIL() << "3 offsets accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("count = 3, allowed values 1, 4, 16"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(gridOffsets(0.0, 4), std::invalid_argument);
}

TEST(Mixing, ShiftedGridCoversTheWholeDrumSquare) {
  // Beads at the four corners of [-R, R]^2: the shifted grid has one more cell per side, and
  // a bead at +R lands in its last cell, at -R in its first.
  const double R = 0.05, h = 0.01;
  Bed bed;
  for (int k = 0; k < 12; ++k) {
    bed.add({-R, -R}, 1e-3, true);
    bed.add({R, R}, 1e-3, false);
    bed.add({-R, R}, 1e-3, true);
    bed.add({R, -R}, 1e-3, false);
  }
  for (const GridOffset& o : gridOffsets(h, 16)) {
    const MixingGrid grid{h, 10.0, o.x_m, o.y_m};
    const MixingResult r = mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, R, 1e-3, grid);
    EXPECT_EQ(r.cellsUsed, 4) << o.x_m << ", " << o.y_m;
    EXPECT_NEAR(r.weightedLacey, 0.5, 1e-12);
  }
}

TEST(Mixing, RejectsOffsetsOutsideTheCell) {
  Bed bed;
  bed.add({0.0, -0.05}, 1e-3, true);
  auto messageOf = [&](const MixingGrid& grid) -> std::string {
    try {
      mixingIndex(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, grid);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(messageOf({0.01, 10.0, 0.01, 0.0}).find(
                "mixingIndex: grid.offsetX_m = 0.01, allowed range [0, 0.01)"),
            std::string::npos) << messageOf({0.01, 10.0, 0.01, 0.0});
  EXPECT_NE(messageOf({0.01, 10.0, 0.0, -1e-6}).find(
                "grid.offsetY_m = -1e-06, allowed range [0, 0.01)"),
            std::string::npos) << messageOf({0.01, 10.0, 0.0, -1e-6});
  EXPECT_NE(messageOf({0.01, 10.0, std::nan(""), 0.0}).find("grid.offsetX_m = nan"),
            std::string::npos);
  EXPECT_EQ(messageOf({0.01, 10.0, 0.00999, 0.005}), "");
  const std::vector<GridOffset> bad = {{0.0, 0.0}, {0.002, 0.02}};
  try {
    mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {0.01, 10.0}, bad);
    FAIL() << "an offset of two cells was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offsets[1].y_m = 0.02, allowed range [0, 0.01)"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {0.01, 10.0},
                                 std::vector<GridOffset>{}),
               std::invalid_argument);
  // The particle checks still apply once for the whole set.
  bed.add({0.2, 0.0}, 1e-3, true);
  EXPECT_THROW(mixingOverOffsets(bed.xy, bed.diameter_m, bed.isSmall, 0.1, 1e-3, {0.01, 10.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace drumseg::analysis
