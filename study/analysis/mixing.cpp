#include "study/analysis/mixing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "study/analysis/check.h"

namespace drumseg::analysis {

using detail::num;

namespace {

// The checks of mixingIndex() that do not depend on the particles' positions or the offset.
void checkArguments(const char* where, std::size_t n, std::size_t nDiameter, std::size_t nSmall,
                    double drumRadius_m, double dSmallRef_m, const MixingGrid& grid) {
  detail::requireSameSize(where, "diameter_m", nDiameter, n);
  detail::requireSameSize(where, "isSmall", nSmall, n);
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  // Named as the study names it: the reference is the mean small-bead diameter.
  detail::requirePositive(where, detail::kSmallReferenceName, dSmallRef_m);
  // At most kMaxCellsAcross cells across the drum: a tiny cell would overflow the cell count.
  detail::requireInRange(where, "grid.cellSize_m", grid.cellSize_m, 2.0 * drumRadius_m / kMaxCellsAcross,
                         2.0 * drumRadius_m);
  detail::requireNonNegative(where, "grid.minOccupancy", grid.minOccupancy);
}

// 0 <= offset < cellSize_m.
void checkOffset(const char* where, const std::string& name, double offset_m, double cellSize_m) {
  if (!(offset_m >= 0.0 && offset_m < cellSize_m)) {
    throw std::invalid_argument(std::string(where) + ": " + name + " = " + num(offset_m) +
                                ", allowed range [0, " + num(cellSize_m) + ") (the cell size)");
  }
}

// Checks every particle (centre inside [-R, R]^2, isSmall 0/1) and returns its equivalent small
// particles e_p = (d_p / dSmallRef)^3.
std::vector<double> equivalents(const char* where, std::span<const Eigen::Vector2d> xy,
                                std::span<const double> diameter_m,
                                std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                double dSmallRef_m) {
  const double invRef3 = 1.0 / (dSmallRef_m * dSmallRef_m * dSmallRef_m);
  std::vector<double> e(xy.size());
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
    const double d = diameter_m[p];
    e[p] = d * d * d * invRef3;  // (d / dSmallRef)^3
  }
  return e;
}

// M on the grid with its corner at (-R - ox, -R - oy), from checked particles and their e_p.
// With ox = oy = 0 every operation is the one the paper's grid always used (x + R + 0.0 is
// x + R exactly), so the zero offset reproduces the earlier results bit for bit.
MixingResult indexOnGrid(std::span<const Eigen::Vector2d> xy, std::span<const double> e,
                         std::span<const std::uint8_t> isSmall, double drumRadius_m,
                         const MixingGrid& grid, double ox, double oy) {
  const int nx = static_cast<int>(std::ceil((2.0 * drumRadius_m + ox) / grid.cellSize_m - 1e-9));
  const int ny = static_cast<int>(std::ceil((2.0 * drumRadius_m + oy) / grid.cellSize_m - 1e-9));
  const double invCell = 1.0 / grid.cellSize_m;
  // Per cell: equivalent small particles, all (N_i) and small only.
  std::vector<double> equivAll(static_cast<std::size_t>(nx) * ny, 0.0);
  std::vector<double> equivSmall(equivAll.size(), 0.0);

  for (std::size_t p = 0; p < xy.size(); ++p) {
    const double x = xy[p].x(), y = xy[p].y();
    const int i = std::min(static_cast<int>((x + drumRadius_m + ox) * invCell), nx - 1);
    const int j = std::min(static_cast<int>((y + drumRadius_m + oy) * invCell), ny - 1);
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    equivAll[c] += e[p];
    if (isSmall[p]) equivSmall[c] += e[p];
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
  if (used == 0) {  // undefined, not 0 ("perfectly mixed")
    r.weightedLacey = r.lacey = r.smallFraction = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const double abar = nSmall / nTotal;
  r.smallFraction = abar;
  if (nSmall == 0.0 || nSmall == nTotal) {  // one kind only: nothing to be mixed, no index
    r.weightedLacey = r.lacey = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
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
  const double s2 = plainSq / used;
  const double s02 = abar * (1.0 - abar);
  const double nMean = nTotal / used;
  const double sR2 = s02 / nMean;
  r.lacey = (s02 - sR2 > 0.0) ? (s02 - s2) / (s02 - sR2)
                              : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace

MixingResult mixingIndex(std::span<const Eigen::Vector2d> xy, std::span<const double> diameter_m,
                         std::span<const std::uint8_t> isSmall, double drumRadius_m,
                         double dSmallRef_m, const MixingGrid& grid) {
  constexpr const char* where = "mixingIndex";
  checkArguments(where, xy.size(), diameter_m.size(), isSmall.size(), drumRadius_m, dSmallRef_m,
                 grid);
  checkOffset(where, "grid.offsetX_m", grid.offsetX_m, grid.cellSize_m);
  checkOffset(where, "grid.offsetY_m", grid.offsetY_m, grid.cellSize_m);
  const std::vector<double> e =
      equivalents(where, xy, diameter_m, isSmall, drumRadius_m, dSmallRef_m);
  return indexOnGrid(xy, e, isSmall, drumRadius_m, grid, grid.offsetX_m, grid.offsetY_m);
}

std::vector<GridOffset> gridOffsets(double cellSize_m, int count) {
  detail::requirePositive("gridOffsets", "cellSize_m", cellSize_m);
  if (count != 1 && count != 4 && count != 16) {
    throw std::invalid_argument("gridOffsets: count = " + std::to_string(count) +
                                ", allowed values 1, 4, 16");
  }
  if (count == 1) return {GridOffset{0.0, 0.0}};
  if (count == 4) {
    const double h = 0.5 * cellSize_m;
    return {GridOffset{0.0, 0.0}, GridOffset{h, 0.0}, GridOffset{0.0, h}, GridOffset{h, h}};
  }
  const double q = 0.25 * cellSize_m;
  std::vector<GridOffset> out;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) out.push_back(GridOffset{i * q, j * q});
  return out;
}

GridMixing mixingOverOffsets(std::span<const Eigen::Vector2d> xy,
                             std::span<const double> diameter_m,
                             std::span<const std::uint8_t> isSmall, double drumRadius_m,
                             double dSmallRef_m, const MixingGrid& grid,
                             std::span<const GridOffset> offsets) {
  constexpr const char* where = "mixingOverOffsets";
  checkArguments(where, xy.size(), diameter_m.size(), isSmall.size(), drumRadius_m, dSmallRef_m,
                 grid);
  if (offsets.empty()) throw std::invalid_argument("mixingOverOffsets: no grid offset given");
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    std::string name = "offsets[";
    name += std::to_string(k);
    name += "]";
    checkOffset(where, name + ".x_m", offsets[k].x_m, grid.cellSize_m);
    checkOffset(where, name + ".y_m", offsets[k].y_m, grid.cellSize_m);
  }
  const std::vector<double> e =
      equivalents(where, xy, diameter_m, isSmall, drumRadius_m, dSmallRef_m);
  GridMixing out;
  out.offsets.assign(offsets.begin(), offsets.end());
  out.results.reserve(offsets.size());
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const GridOffset& o : offsets) {
    out.results.push_back(indexOnGrid(xy, e, isSmall, drumRadius_m, grid, o.x_m, o.y_m));
    const double m = out.results.back().weightedLacey;
    sum += m;
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  out.mean = sum / static_cast<double>(offsets.size());
  out.spread = std::isnan(sum) ? sum : hi - lo;  // min/max skip a NaN, the sum does not
  return out;
}

GridMixing mixingOverOffsets(std::span<const Eigen::Vector2d> xy,
                             std::span<const double> diameter_m,
                             std::span<const std::uint8_t> isSmall, double drumRadius_m,
                             double dSmallRef_m, const MixingGrid& grid) {
  detail::requirePositive("mixingOverOffsets", "grid.cellSize_m", grid.cellSize_m);
  const std::vector<GridOffset> offsets = gridOffsets(grid.cellSize_m, 4);
  return mixingOverOffsets(xy, diameter_m, isSmall, drumRadius_m, dSmallRef_m, grid, offsets);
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
