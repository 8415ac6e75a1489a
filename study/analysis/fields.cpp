#include "study/analysis/fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "study/analysis/check.h"

namespace drumseg::analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

AffineMoments::Estimate AffineMoments::estimate(int dim, double cellSize_m) const {
  Estimate e;
  if (n < 1) return e;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  // Samples spread in two dimensions: the affine fit is well posed.
  const double h2 = cellSize_m * cellSize_m;
  e.affine = n >= 4 && cxx * cyy - cxy * cxy > 1e-6 * h2 * h2;
  double rssAffine = 0, rssMean = 0;
  for (int c = 0; c < 3; ++c) {
    const double mean = sv[c] / n;
    const double rssC = std::max(svv[c] - sv[c] * mean, 0.0);
    if (c < dim) rssMean += rssC;
    if (e.affine) {
      Eigen::Matrix3d a;
      a << n, sx, sy, sx, sxx, sxy, sy, sxy, syy;
      const Eigen::Vector3d b(sv[c], svx[c], svy[c]);
      const Eigen::Vector3d beta = a.ldlt().solve(b);
      e.mean[c] = beta[0];
      if (c < dim) rssAffine += std::max(svv[c] - beta.dot(b), 0.0);
    } else {
      e.mean[c] = mean;
    }
  }
  e.temperatureCellMean = n > 1 ? rssMean / (dim * (n - 1)) : 0.0;
  e.temperature = e.affine ? rssAffine / (dim * (n - 3)) : e.temperatureCellMean;
  return e;
}

FieldAccumulator::FieldAccumulator(double drumRadius_m, const FieldGridParams& params)
    : radius_m_(drumRadius_m), params_(params) {
  constexpr const char* where = "FieldAccumulator";
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  detail::requireInRange(where, "FieldGridParams.cellSize_m", params.cellSize_m,
                         std::numeric_limits<double>::min(), 2 * drumRadius_m);
  detail::requireInRange(where, "FieldGridParams.minSamples", params.minSamples, 4, 1e12);
  nSide_ = static_cast<int>(std::ceil(2 * drumRadius_m / params.cellSize_m - 1e-9));
  cells_.resize(static_cast<std::size_t>(nSide_) * nSide_);
}

void FieldAccumulator::addFrame(std::span<const Eigen::Vector3d> position_m,
                                std::span<const Eigen::Vector3d> velocity_mps) {
  detail::requireSameSize("FieldAccumulator::addFrame", "velocity_mps", velocity_mps.size(),
                          position_m.size());
  const double h = params_.cellSize_m, inv = 1.0 / h, R = radius_m_;
  for (std::size_t p = 0; p < position_m.size(); ++p) {
    const double fx = (position_m[p].x() + R) * inv, fy = (position_m[p].y() + R) * inv;
    if (!(fx >= 0 && fy >= 0 && fx < nSide_ && fy < nSide_)) continue;
    const int i = static_cast<int>(fx), j = static_cast<int>(fy);
    // Local coordinates from the cell centre, in m.
    cells_[static_cast<std::size_t>(j) * nSide_ + i].add((fx - i - 0.5) * h, (fy - j - 0.5) * h,
                                                         velocity_mps[p]);
  }
  ++frames_;
}

VelocityField FieldAccumulator::result() const {
  VelocityField f;
  f.nx = f.ny = nSide_;
  f.cellSize_m = params_.cellSize_m;
  f.x0_m = f.y0_m = -radius_m_;
  f.frames = frames_;
  const std::size_t nc = cells_.size();
  f.vx_mps.assign(nc, kNaN);
  f.vy_mps.assign(nc, kNaN);
  f.temperature_m2ps2.assign(nc, kNaN);
  f.temperatureCellMean_m2ps2.assign(nc, kNaN);
  f.samples.assign(nc, 0);
  const int dim = params_.inPlane ? 2 : 3;
  for (std::size_t c = 0; c < nc; ++c) {
    f.samples[c] = static_cast<std::int64_t>(cells_[c].n);
    if (cells_[c].n < params_.minSamples) continue;
    const AffineMoments::Estimate e = cells_[c].estimate(dim, params_.cellSize_m);
    f.vx_mps[c] = e.mean.x();
    f.vy_mps[c] = e.mean.y();
    f.temperature_m2ps2[c] = e.temperature;
    f.temperatureCellMean_m2ps2[c] = e.temperatureCellMean;
  }
  return f;
}

ProfileAccumulator::ProfileAccumulator(double drumRadius_m, const ProfileParams& params)
    : radius_m_(drumRadius_m), params_(params) {
  constexpr const char* where = "ProfileAccumulator";
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  detail::requireInRange(where, "ProfileParams.surfaceAngle_deg", params.surfaceAngle_deg,
                         -90.0, 90.0);
  detail::requireInRange(where, "ProfileParams.bandWidth_m", params.bandWidth_m,
                         std::numeric_limits<double>::min(), 2 * drumRadius_m);
  detail::requireInRange(where, "ProfileParams.binWidth_m", params.binWidth_m,
                         std::numeric_limits<double>::min(), drumRadius_m);
  detail::requireInRange(where, "ProfileParams.minSamples", params.minSamples, 4, 1e12);
  if (!(params.surfaceDensityFraction > 0 && params.surfaceDensityFraction < 1)) {
    throw std::invalid_argument(std::string(where) + ": ProfileParams.surfaceDensityFraction = " +
                                detail::num(params.surfaceDensityFraction) +
                                ", allowed range (0, 1)");
  }
  const double a = params.surfaceAngle_deg * 3.14159265358979323846 / 180.0;
  t_ = {std::cos(a), std::sin(a)};
  n_ = {-std::sin(a), std::cos(a)};
  nBins_ = static_cast<int>(std::ceil(2 * drumRadius_m / params.binWidth_m - 1e-9));
  bins_.resize(nBins_);
}

void ProfileAccumulator::addFrame(std::span<const Eigen::Vector3d> position_m,
                                  std::span<const Eigen::Vector3d> velocity_mps) {
  detail::requireSameSize("ProfileAccumulator::addFrame", "velocity_mps", velocity_mps.size(),
                          position_m.size());
  const double halfBand = 0.5 * params_.bandWidth_m, bw = params_.binWidth_m, R = radius_m_;
  for (std::size_t p = 0; p < position_m.size(); ++p) {
    const Eigen::Vector2d x = position_m[p].head<2>();
    const double across = x.dot(t_);
    if (std::abs(across) > halfBand) continue;
    const double fs = (x.dot(n_) + R) / bw;
    if (!(fs >= 0 && fs < nBins_)) continue;
    const int k = static_cast<int>(fs);
    const double sCentre = -R + (k + 0.5) * bw;
    // Local coordinates from the bin centre on the line, in the (t, n) frame.
    bins_[k].add(across, x.dot(n_) - sCentre,
                 Eigen::Vector3d(velocity_mps[p].head<2>().dot(t_),
                                 velocity_mps[p].head<2>().dot(n_), velocity_mps[p].z()));
  }
  ++frames_;
}

VelocityProfile ProfileAccumulator::result() const {
  VelocityProfile pr;
  pr.frames = frames_;
  const int dim = params_.inPlane ? 2 : 3;
  const double bw = params_.binWidth_m;
  pr.s_m.resize(nBins_);
  pr.alongSurface_mps.assign(nBins_, kNaN);
  pr.normal_mps.assign(nBins_, kNaN);
  pr.temperature_m2ps2.assign(nBins_, kNaN);
  pr.samplesPerFrame.assign(nBins_, 0.0);
  std::vector<double> occupied;
  for (int k = 0; k < nBins_; ++k) {
    pr.s_m[k] = -radius_m_ + (k + 0.5) * bw;
    pr.samplesPerFrame[k] = frames_ > 0 ? bins_[k].n / frames_ : 0.0;
    if (bins_[k].n < params_.minSamples) continue;
    occupied.push_back(pr.samplesPerFrame[k]);
    // The fit's cell scale for the degeneracy test: the bin is bw by bandWidth.
    const AffineMoments::Estimate e =
        bins_[k].estimate(dim, std::sqrt(bw * params_.bandWidth_m));
    pr.alongSurface_mps[k] = e.mean.x();
    pr.normal_mps[k] = e.mean.y();
    pr.temperature_m2ps2[k] = e.temperature;
  }
  pr.surface_m = pr.activeLayerBase_m = pr.activeLayerThickness_m = kNaN;
  pr.activeLayerTemperature_m2ps2 = pr.activeLayerShearRate_1ps = kNaN;
  if (occupied.empty()) return pr;
  std::nth_element(occupied.begin(), occupied.begin() + occupied.size() / 2, occupied.end());
  const double threshold = params_.surfaceDensityFraction * occupied[occupied.size() / 2];
  // Free surface: the outermost bin at or above the threshold, interpolated to the crossing.
  int top = -1;
  for (int k = nBins_ - 1; k >= 0; --k) {
    if (bins_[k].n >= params_.minSamples && pr.samplesPerFrame[k] >= threshold) {
      top = k;
      break;
    }
  }
  if (top < 0) return pr;
  if (top + 1 < nBins_) {
    const double d0 = pr.samplesPerFrame[top], d1 = pr.samplesPerFrame[top + 1];
    pr.surface_m = pr.s_m[top] + bw * (d0 - threshold) / (d0 - d1);
  } else {
    pr.surface_m = pr.s_m[top] + 0.5 * bw;
  }
  // Base of the flowing layer: walking down from the surface, the first bin with u >= 0 below a
  // bin with u < 0.
  for (int k = top; k > 0; --k) {
    const double uAbove = pr.alongSurface_mps[k], uBelow = pr.alongSurface_mps[k - 1];
    if (std::isnan(uAbove) || std::isnan(uBelow)) break;
    if (uAbove < 0 && uBelow >= 0) {
      pr.activeLayerBase_m = pr.s_m[k - 1] + bw * uBelow / (uBelow - uAbove);
      pr.activeLayerThickness_m = pr.surface_m - pr.activeLayerBase_m;
      double sumT = 0, sumN = 0;
      for (int j = 0; j < nBins_; ++j) {
        if (pr.s_m[j] < pr.activeLayerBase_m || pr.s_m[j] > pr.surface_m) continue;
        if (std::isnan(pr.temperature_m2ps2[j])) continue;
        sumT += pr.temperature_m2ps2[j] * bins_[j].n;
        sumN += bins_[j].n;
      }
      if (sumN > 0) pr.activeLayerTemperature_m2ps2 = sumT / sumN;
      if (pr.s_m[top] > pr.activeLayerBase_m)
        pr.activeLayerShearRate_1ps = -pr.alongSurface_mps[top] / (pr.s_m[top] - pr.activeLayerBase_m);
      break;
    }
  }
  return pr;
}

}  // namespace drumseg::analysis
