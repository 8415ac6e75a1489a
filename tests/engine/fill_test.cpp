// Bead counts in closed form; fillDrum builds a settled, levelled bed, the same for a seed.
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::stateOf;
using testing::testParams;

TEST(Fill, BeadCountsFollowFromFillPackingAndVolumeRatio) {
  SimParams p = testParams(0.05, 0.01);
  FillParams f;
  f.packingFraction = 0.622;
  f.volumeRatio = 1.0;
  // The LAMMPS anchor's numbers for this case: 3,951 big + 37,850 small.
  EXPECT_EQ(beadCounts(p, f), std::make_pair(3951, 37850));
  // Closed form for monodisperse beads: n = fill * V * phi / (1 + ratio) / (pi d^3 / 6).
  p.big = {2e-3, 2e-3};
  p.small = {1e-3, 1e-3};
  f.volumeRatio = 0.5;
  const double vSolid = 0.5 * std::numbers::pi * 0.05 * 0.05 * 0.01 * 0.622;
  const auto [nb, ns] = beadCounts(p, f);
  EXPECT_EQ(nb, std::lround(vSolid / 1.5 / (std::numbers::pi / 6 * 8e-9)));
  EXPECT_EQ(ns, std::lround(vSolid * 0.5 / 1.5 / (std::numbers::pi / 6 * 1e-9)));
  f.fillFraction = 1.5;
  EXPECT_THROW(beadCounts(p, f), ParameterError);
}

TEST(Fill, SettledLevelledBedWithoutOverlapSameForASeed) {
  SimParams p = testParams(0.01, 0.005);
  FillParams f;
  f.maxSettleTime_s = 0.4;
  f.settleKineticEnergy_J = 1e-11;
  const auto [nb, ns] = beadCounts(p, f);
  Simulation a(p);
  const FillReport r = fillDrum(a, f);
  EXPECT_LE(r.nBig, nb);
  EXPECT_LE(r.nSmall, ns);
  EXPECT_GT(r.nBig + r.nSmall, 0.9 * (nb + ns));
  EXPECT_EQ(a.particleCount(), static_cast<std::size_t>(r.nBig + r.nSmall));
  EXPECT_NEAR(r.fillFraction, 0.5, 0.05);
  EXPECT_GT(r.packingFraction, 0.45);
  EXPECT_LT(r.packingFraction, 0.70);
  EXPECT_LT(r.finalKineticEnergy_J, f.settleKineticEnergy_J);
  EXPECT_GT(r.settleTime_s, 0.0);
  // At rest, nothing deeply overlapping, everything inside.
  const FrameState s = stateOf(a);
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_LT(std::hypot(s.position[i].x(), s.position[i].y()), p.drum.radius_m);
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double d = (s.position[i] - s.position[j]).norm();
      worst = std::max(worst, (s.radius_m[i] + s.radius_m[j] - d) / std::min(s.radius_m[i], s.radius_m[j]));
    }
  }
  EXPECT_LT(worst, 0.05);
  Simulation b(p);
  fillDrum(b, f);
  EXPECT_EQ(a.checkpoint(), b.checkpoint());
  EXPECT_THROW(fillDrum(b, f), std::logic_error);  // not empty
}

}  // namespace
}  // namespace drumseg
