// Time-averaged velocity and granular-temperature fields on a square grid over the cross-section
// (paper Figs. 10, 12, 15), and the velocity profile along the line through the drum centre
// perpendicular to the free surface (Fig. 10(d), Fig. 11) with the active-layer thickness.
//
// Averaging: every bead in every added frame is one sample (number average, not mass-weighted);
// samples of all frames are pooled per cell, so the mean is over all steady-state frames.
//
// Mean velocity: in each cell the velocity is fitted, over all pooled samples, by an affine
// field v(x) = v0 + G (x - x_c) (least squares, x_c the cell centre); the reported mean is v0, the
// estimate at the cell centre. A rigid-body rotation is affine, so it is reproduced exactly.
// Cells whose samples do not span two dimensions fall back to the plain cell mean.
//
// Granular temperature: T = (1/dim) <|v - <v>(x)|^2>, the fluctuation about the local mean
// field, here the affine fit: T = sum over samples and components of the squared residual /
// (dim * (n - 3)) (unbiased for the 3 fitted coefficients per component). dim = 3 with all three
// velocity components (default), or 2 with the in-plane ones (inPlane = true). Fluctuations about
// the affine fit exclude the mean shear across a cell, so a rigid rotation gives T = 0 exactly.
// temperatureCellMean_m2ps2 is the common simpler variant about the plain cell mean
// (sum |v - vbar_cell|^2 / (dim (n - 1))), which includes the mean shear inside the cell.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace drumseg::analysis {

// Sums of one cell, in coordinates relative to a reference point (the cell centre).
struct AffineMoments {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  double sv[3] = {0, 0, 0}, svx[3] = {0, 0, 0}, svy[3] = {0, 0, 0}, svv[3] = {0, 0, 0};
  void add(double dx, double dy, const Eigen::Vector3d& v) {
    n += 1;
    sx += dx;
    sy += dy;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
    for (int c = 0; c < 3; ++c) {
      sv[c] += v[c];
      svx[c] += v[c] * dx;
      svy[c] += v[c] * dy;
      svv[c] += v[c] * v[c];
    }
  }
  struct Estimate {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // affine fit at the reference point, m/s
    double temperature = 0;                          // about the affine fit, m^2/s^2
    double temperatureCellMean = 0;                  // about the plain mean, m^2/s^2
    bool affine = false;                             // false: fell back to the plain mean
  };
  // dim = 2 uses the x and y components only. cellSize_m scales the degeneracy test.
  Estimate estimate(int dim, double cellSize_m) const;
};

struct FieldGridParams {
  double cellSize_m = 0.005;  // side of a square cell, > 0
  int minSamples = 10;        // cells with fewer pooled samples are NaN, >= 4
  bool inPlane = false;       // granular temperature from vx, vy only (dim 2) instead of dim 3
};

struct VelocityField {
  int nx = 0, ny = 0;         // cells along x and y
  double cellSize_m = 0;
  double x0_m = 0, y0_m = 0;  // lower-left corner of cell (0, 0); here (-R, -R)
  int frames = 0;             // frames averaged
  // Row-major, index = j * nx + i; centre of cell (i, j) = (x0 + (i + 1/2) h, y0 + (j + 1/2) h).
  std::vector<double> vx_mps, vy_mps;            // mean velocity at the cell centre (NaN: empty)
  std::vector<double> temperature_m2ps2;         // granular temperature, affine mean (see top)
  std::vector<double> temperatureCellMean_m2ps2; // granular temperature about the cell mean
  std::vector<std::int64_t> samples;             // pooled bead-frame samples per cell
  Eigen::Vector2d cellCentre(int i, int j) const {
    return {x0_m + (i + 0.5) * cellSize_m, y0_m + (j + 0.5) * cellSize_m};
  }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
};

// Accumulates frames; result() may be called at any time.
class FieldAccumulator {
 public:
  // Grid over [-R, R]^2. Throws std::invalid_argument for parameters out of range.
  FieldAccumulator(double drumRadius_m, const FieldGridParams& params = {});
  // position_m, velocity_mps: one entry per bead (3D; x-y is the cross-section). Beads outside
  // the grid square are ignored.
  void addFrame(std::span<const Eigen::Vector3d> position_m,
                std::span<const Eigen::Vector3d> velocity_mps);
  VelocityField result() const;

 private:
  double radius_m_;
  FieldGridParams params_;
  int nSide_;
  int frames_ = 0;
  std::vector<AffineMoments> cells_;
};

// The band of Fig. 10(d): a strip bandWidth_m wide, centred on the line through the drum centre
// along the upward normal of the free surface, n = (-sin a, cos a) for a surface at angle a
// (repose.h convention). Position along it: s = x . n (0 at the drum centre, > 0 towards the
// surface). Velocity along the surface: u = v . t, t = (cos a, sin a), > 0 up the slope. The
// passive bed turns rigidly counter-clockwise, v = omega z x (s n) = -omega s t, so u = -omega s,
// > 0 below the centre; the flowing layer runs down the slope, u < 0.
struct ProfileParams {
  double surfaceAngle_deg = 0;       // free-surface angle (e.g. the steady mean repose angle)
  double bandWidth_m = 0.01;         // strip width across the line (paper: 1 cm), > 0
  double binWidth_m = 0.002;         // bin length along the line, > 0
  int minSamples = 10;               // bins with fewer pooled samples are NaN, >= 4
  double surfaceDensityFraction = 0.5;  // free surface: where the samples per bin fall below
                                        // this share of the median occupied bin, (0, 1)
  bool inPlane = false;              // granular temperature dim 2 instead of 3
};

// Active-layer rule: the free surface s_surf is where the bead density along the line drops
// below surfaceDensityFraction of the median occupied bin (linear interpolation between bin
// centres); the base of the active layer s_0 is the first zero of u below the surface (u < 0 in
// the flowing layer above it, >= 0 below it; linear interpolation). thickness = s_surf - s_0.
// Shear rate of the layer (the slope of Fig. 11's profiles): the mean du/ds between the base
// (u = 0) and the centre s_top of the surface bin, -u(s_top) / (s_top - s_0). A two-point slope,
// because the layer spans only 1-3 bins in a small drum; for a linear profile it is exact.
struct VelocityProfile {
  std::vector<double> s_m;               // bin centres along the normal line
  std::vector<double> alongSurface_mps;  // u = v . t at the bin centre (affine fit), NaN: empty
  std::vector<double> normal_mps;        // v . n
  std::vector<double> temperature_m2ps2; // granular temperature (affine mean, as the grid)
  std::vector<double> samplesPerFrame;   // beads per bin per frame (a density measure)
  double surface_m = 0;                  // s of the free surface (NaN: not found)
  double activeLayerBase_m = 0;          // s of the zero of u below the surface (NaN: none)
  double activeLayerThickness_m = 0;     // surface_m - activeLayerBase_m (NaN: none)
  double activeLayerTemperature_m2ps2 = 0;  // sample-weighted mean granular temperature of the
                                            // bins with centres between base and surface (the
                                            // paper's Fig. 12 quantity; NaN: no active layer)
  double activeLayerShearRate_1ps = 0;      // -u(s_top) / (s_top - s_0), > 0 (NaN: no layer)
  int frames = 0;
};

class ProfileAccumulator {
 public:
  ProfileAccumulator(double drumRadius_m, const ProfileParams& params);
  void addFrame(std::span<const Eigen::Vector3d> position_m,
                std::span<const Eigen::Vector3d> velocity_mps);
  VelocityProfile result() const;

 private:
  double radius_m_;
  ProfileParams params_;
  Eigen::Vector2d t_, n_;
  int nBins_;
  int frames_ = 0;
  std::vector<AffineMoments> bins_;
};

}  // namespace drumseg::analysis
