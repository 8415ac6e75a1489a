// Weighted Lacey mixing index on a square grid over the drum cross-section (paper eqs. 8-10,
// Fig. 4), and the classical Lacey index from the same cells.
//
// Definitions used (all sums over the cells that are used, see below):
//   e_p   = (d_p / dSmallRef)^3          equivalent small particles of particle p (paper: "the
//                                        equivalent number ratio ... is the cube of the diameter
//                                        ratio"); a small bead of diameter dSmallRef counts 1.
//   N_i   = sum_{p in cell i} e_p        equivalent small particles in cell i (eq. 10)
//   a_i   = sum_{p small, in i} e_p / N_i
//                                        small-particle VOLUME fraction of cell i (e_p is
//                                        proportional to the bead volume)
//   k_i   = N_i / N, N = sum_i N_i       weight of cell i (eq. 10); k = sum_i k_i = 1 (eq. 9)
//   abar  = sum_i N_i a_i / N            overall small-particle volume fraction of the used
//                                        cells (so abar is the k-weighted mean of a_i)
//   M     = sqrt( sum_i k_i (a_i - abar)^2 / k )      eq. 8 with the square the print lost.
// M is the weighted standard deviation of the cell small-particle fraction: 0 for a perfect mix
// (every cell at abar), up to sqrt(abar (1 - abar)) for full segregation (every cell pure).
// Lower M = better mixed.
//
// Classical Lacey (Lacey 1954), from the same used cells, unweighted over cells:
//   s^2   = (1/n_c) sum_i (a_i - abar)^2   n_c = cellsUsed
//   s0^2  = abar (1 - abar)                fully segregated
//   sR^2  = abar (1 - abar) / nbar         random mixture, nbar = N / n_c the mean number of
//                                          equivalent small particles per used cell
//   lacey = (s0^2 - s^2) / (s0^2 - sR^2)   0 = segregated, ~1 = random (can exceed 1 slightly
//                                          by chance). NaN when s0^2 - sR^2 <= 0 (one species
//                                          only, or nbar <= 1): undefined there.
//
// Grid: cells of side cellSize_m with a corner at (-R - ox, -R - oy), (ox, oy) the grid's offset
// (0 <= ox, oy < cellSize; the paper's grid has ox = oy = 0), covering the square [-R, R]^2
// (ceil((2R + ox) / cellSize) cells along x, the same with oy along y: one more cell per side
// where the shift needs it). A particle belongs to the cell of its centre. A cell is used when
// N_i >= minOccupancy; cells below that (near the free surface and the wall, mostly empty) are
// skipped, as the paper's grid keeps only cells inside the bed.
//
// Grid robustness: for a sparse bed M depends on where the grid starts (a cell cut by the free
// surface or by a segregation boundary holds a different mix when shifted).
// mixingOverOffsets() computes M over a stated set of offsets and reports each, their mean and
// their spread (max - min). gridOffsets(cellSize, n) gives the sets used by the study:
//   n = 1   the paper's grid only: (0, 0)
//   n = 4   the default: the paper's grid and the three half-cell shifts, h = cellSize / 2:
//           (0, 0), (h, 0), (0, h), (h, h)
//   n = 16  quarter-cell shifts 4 x 4, q = cellSize / 4: (i q, j q), i, j = 0..3, i fastest.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace drumseg::analysis {

// The finest grid: 4096 cells across the drum (16.8 M cells), far finer than a bead.
constexpr double kMaxCellsAcross = 4096;

// Square grid over the drum cross-section (x-y plane, drum centre at the origin).
struct MixingGrid {
  double cellSize_m = 0.01;          // side of a square cell (paper Fig. 4)
  double minOccupancy = 10.0;        // cells with fewer equivalent small particles are skipped
  double offsetX_m = 0.0;            // grid corner at (-R - offsetX_m, -R - offsetY_m),
  double offsetY_m = 0.0;            //   each in [0, cellSize_m); 0 = the paper's grid
};

struct MixingResult {
  double weightedLacey = 0;   // M = sqrt( sum k_i (a_i - abar)^2 / sum k_i ), eqs. 8-10
  double lacey = 0;           // (s0^2 - s^2) / (s0^2 - sR^2), classical Lacey
  double smallFraction = 0;   // abar: overall small-particle volume fraction
  int cellsUsed = 0;
};

// xy: particle centres projected on the cross-section; diameter_m: each particle's diameter;
// isSmall: 1 for the small species; dSmallRef_m: the diameter that defines one "equivalent small
// particle" (a particle counts (d/dSmallRef)^3 equivalents).
// Throws std::invalid_argument for spans of different sizes, a non-positive radius, reference
// diameter or cell size, a cell size under 2 R / kMaxCellsAcross, a negative minOccupancy, an
// offset outside [0, cellSize_m) (naming grid.offsetX_m or grid.offsetY_m), an isSmall value
// other than 0/1, or a centre outside the square [-R, R]^2 (naming the particle index and its
// position).
// With no used cell (none reaches minOccupancy) the index is undefined: weightedLacey, lacey and
// smallFraction are NaN and cellsUsed is 0, never M = 0, which would read "perfectly mixed".
// Used cells holding one kind only (smallFraction 0 or 1) leave the indices NaN as well.
MixingResult mixingIndex(std::span<const Eigen::Vector2d> xy, std::span<const double> diameter_m,
                         std::span<const std::uint8_t> isSmall, double drumRadius_m,
                         double dSmallRef_m, const MixingGrid& grid);

// One placement of the grid: its corner at (-R - x_m, -R - y_m).
struct GridOffset {
  double x_m = 0.0, y_m = 0.0;
};

// The offset sets of the header comment: count 1, 4 (default) or 16. Throws
// std::invalid_argument for another count or a cell size that is not finite and > 0.
std::vector<GridOffset> gridOffsets(double cellSize_m, int count = 4);

// M over a set of grid offsets.
struct GridMixing {
  std::vector<GridOffset> offsets;
  std::vector<MixingResult> results;  // per offset, in the order of `offsets`
  double mean = 0;    // mean of results[k].weightedLacey over the offsets
  double spread = 0;  // max - min of results[k].weightedLacey over the offsets
};

// mixingIndex() at each of `offsets` (each replaces grid.offsetX_m / offsetY_m); results[k] is
// bit-for-bit mixingIndex() with that offset. The particles are checked and weighted once.
// Throws as mixingIndex() does (an offset outside [0, cellSize_m) names its index), and for an
// empty set of offsets.
GridMixing mixingOverOffsets(std::span<const Eigen::Vector2d> xy,
                             std::span<const double> diameter_m,
                             std::span<const std::uint8_t> isSmall, double drumRadius_m,
                             double dSmallRef_m, const MixingGrid& grid,
                             std::span<const GridOffset> offsets);
// The same over the default set, gridOffsets(grid.cellSize_m, 4).
GridMixing mixingOverOffsets(std::span<const Eigen::Vector2d> xy,
                             std::span<const double> diameter_m,
                             std::span<const std::uint8_t> isSmall, double drumRadius_m,
                             double dSmallRef_m, const MixingGrid& grid);

// The layer a camera sees through the front faceplate (z = +L/2): particles touching it,
//   z + d/2 >= L/2 - tolerance_m.
// The tolerance absorbs the contact overlap and float32 storage; it is recorded with results.
struct SurfaceLayerRule {
  double tolerance_m = 1e-4;  // >= 0
};

// 1 for each particle in the front layer (see SurfaceLayerRule), else 0. position_m: 3D
// centres (z along the drum axis). Throws std::invalid_argument for mismatched sizes, a
// non-positive drumLength_m or a negative tolerance.
std::vector<std::uint8_t> frontLayerMask(std::span<const Eigen::Vector3d> position_m,
                                         std::span<const double> diameter_m,
                                         double drumLength_m, const SurfaceLayerRule& rule);

// The mixing index of the bulk (all particles) and of the front layer of one frame, on the same
// grid. The front layer uses the same minOccupancy, in equivalent small particles.
struct LayerMixing {
  MixingResult bulk;
  MixingResult surface;
  int surfaceParticles = 0;  // particles in the front layer
};
LayerMixing bulkAndSurfaceMixing(std::span<const Eigen::Vector3d> position_m,
                                 std::span<const double> diameter_m,
                                 std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                 double drumLength_m, double dSmallRef_m, const MixingGrid& grid,
                                 const SurfaceLayerRule& rule);

// Mean diameter of the particles with isSmall == 1: the natural dSmallRef_m (the paper's
// "equivalent particles are based on small particles"). Throws if there is no small particle.
double meanSmallDiameter(std::span<const double> diameter_m, std::span<const std::uint8_t> isSmall);

}  // namespace drumseg::analysis
