#include "study/analysis/mixing.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "study/analysis/check.h"

namespace drumseg::analysis {

using detail::num;

MixingResult mixingIndex(std::span<const Eigen::Vector2d> xy, std::span<const double> diameter_m,
                         std::span<const std::uint8_t> isSmall, double drumRadius_m,
                         double dSmallRef_m, const MixingGrid& grid) {
  constexpr const char* where = "mixingIndex";
  detail::requireSameSize(where, "diameter_m", diameter_m.size(), xy.size());
  detail::requireSameSize(where, "isSmall", isSmall.size(), xy.size());
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  detail::requirePositive(where, "dSmallRef_m", dSmallRef_m);
  // At most kMaxCellsAcross cells across the drum: a tiny cell would overflow the cell count.
  detail::requireInRange(where, "grid.cellSize_m", grid.cellSize_m, 2.0 * drumRadius_m / kMaxCellsAcross,
                         2.0 * drumRadius_m);
  detail::requireNonNegative(where, "grid.minOccupancy", grid.minOccupancy);

  const int nSide = static_cast<int>(std::ceil(2.0 * drumRadius_m / grid.cellSize_m - 1e-9));
  const double invCell = 1.0 / grid.cellSize_m;
  const double invRef3 = 1.0 / (dSmallRef_m * dSmallRef_m * dSmallRef_m);
  // Per cell: equivalent small particles, all (N_i) and small only.
  std::vector<double> equivAll(static_cast<std::size_t>(nSide) * nSide, 0.0);
  std::vector<double> equivSmall(equivAll.size(), 0.0);

  for (std::size_t p = 0; p < xy.size(); ++p) {
    const double x = xy[p].x(), y = xy[p].y();
    if (!(std::abs(x) <= drumRadius_m && std::abs(y) <= drumRadius_m)) {
      throw std::invalid_argument(std::string(where) + ": particle " + std::to_string(p) +
                                  " at (" + num(x) + ", " + num(y) +
                                  ") m lies outside the drum square [-R, R]^2, R = " +
                                  num(drumRadius_m) + " m");
    }
    if (isSmall[p] > 1) {
      throw std::invalid_argument(std::string(where) + ": isSmall[" + std::to_string(p) +
                                  "] = " + std::to_string(isSmall[p]) + ", must be 0 or 1");
    }
    const int i = std::min(static_cast<int>((x + drumRadius_m) * invCell), nSide - 1);
    const int j = std::min(static_cast<int>((y + drumRadius_m) * invCell), nSide - 1);
    const double d = diameter_m[p];
    const double e = d * d * d * invRef3;  // (d / dSmallRef)^3
    const std::size_t c = static_cast<std::size_t>(j) * nSide + i;
    equivAll[c] += e;
    if (isSmall[p]) equivSmall[c] += e;
  }

  // abar over the used cells: the N_i-weighted mean of a_i.
  double nTotal = 0.0, nSmall = 0.0;
  int used = 0;
  for (std::size_t c = 0; c < equivAll.size(); ++c) {
    if (equivAll[c] > 0.0 && equivAll[c] >= grid.minOccupancy) {
      nTotal += equivAll[c];
      nSmall += equivSmall[c];
      ++used;
    }
  }
  MixingResult r;
  r.cellsUsed = used;
  if (used == 0) {
    r.lacey = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const double abar = nSmall / nTotal;
  double weightedSq = 0.0, plainSq = 0.0;
  for (std::size_t c = 0; c < equivAll.size(); ++c) {
    if (equivAll[c] > 0.0 && equivAll[c] >= grid.minOccupancy) {
      const double dev = equivSmall[c] / equivAll[c] - abar;
      weightedSq += (equivAll[c] / nTotal) * dev * dev;  // k_i (a_i - abar)^2, eq. 8, 10
      plainSq += dev * dev;
    }
  }
  // k = sum k_i = 1 over the used cells (eq. 9).
  r.weightedLacey = std::sqrt(weightedSq);
  r.smallFraction = abar;
  const double s2 = plainSq / used;
  const double s02 = abar * (1.0 - abar);
  const double nMean = nTotal / used;
  const double sR2 = s02 / nMean;
  r.lacey = (s02 - sR2 > 0.0) ? (s02 - s2) / (s02 - sR2)
                              : std::numeric_limits<double>::quiet_NaN();
  return r;
}

std::vector<std::uint8_t> frontLayerMask(std::span<const Eigen::Vector3d> position_m,
                                         std::span<const double> diameter_m,
                                         double drumLength_m, const SurfaceLayerRule& rule) {
  constexpr const char* where = "frontLayerMask";
  detail::requireSameSize(where, "diameter_m", diameter_m.size(), position_m.size());
  detail::requirePositive(where, "drumLength_m", drumLength_m);
  detail::requireNonNegative(where, "SurfaceLayerRule.tolerance_m", rule.tolerance_m);
  const double zFront = 0.5 * drumLength_m - rule.tolerance_m;
  std::vector<std::uint8_t> mask(position_m.size());
  for (std::size_t p = 0; p < position_m.size(); ++p) {
    mask[p] = (position_m[p].z() + 0.5 * diameter_m[p] >= zFront) ? 1 : 0;
  }
  return mask;
}

LayerMixing bulkAndSurfaceMixing(std::span<const Eigen::Vector3d> position_m,
                                 std::span<const double> diameter_m,
                                 std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                 double drumLength_m, double dSmallRef_m, const MixingGrid& grid,
                                 const SurfaceLayerRule& rule) {
  detail::requireSameSize("bulkAndSurfaceMixing", "isSmall", isSmall.size(), position_m.size());
  const std::vector<std::uint8_t> front = frontLayerMask(position_m, diameter_m, drumLength_m, rule);
  std::vector<Eigen::Vector2d> xy(position_m.size());
  std::vector<Eigen::Vector2d> xyFront;
  std::vector<double> dFront;
  std::vector<std::uint8_t> smallFront;
  xyFront.reserve(position_m.size() / 4);
  dFront.reserve(position_m.size() / 4);
  smallFront.reserve(position_m.size() / 4);
  for (std::size_t p = 0; p < position_m.size(); ++p) {
    xy[p] = position_m[p].head<2>();
    if (front[p]) {
      xyFront.push_back(xy[p]);
      dFront.push_back(diameter_m[p]);
      smallFront.push_back(isSmall[p]);
    }
  }
  LayerMixing out;
  out.bulk = mixingIndex(xy, diameter_m, isSmall, drumRadius_m, dSmallRef_m, grid);
  out.surface = mixingIndex(xyFront, dFront, smallFront, drumRadius_m, dSmallRef_m, grid);
  out.surfaceParticles = static_cast<int>(xyFront.size());
  return out;
}

double meanSmallDiameter(std::span<const double> diameter_m,
                         std::span<const std::uint8_t> isSmall) {
  detail::requireSameSize("meanSmallDiameter", "isSmall", isSmall.size(), diameter_m.size());
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < diameter_m.size(); ++p) {
    if (isSmall[p]) {
      sum += diameter_m[p];
      ++n;
    }
  }
  if (n == 0) throw std::invalid_argument("meanSmallDiameter: no particle has isSmall == 1");
  return sum / static_cast<double>(n);
}

}  // namespace drumseg::analysis
