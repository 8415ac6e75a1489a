#include "study/analysis/regime_measure.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "study/analysis/bead_cells.h"
#include "study/analysis/check.h"

namespace drumseg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// Free-flight flags: bead p is airborne when the cylinder wall and every other bead are at
// least `gap` from its surface (bead_cells.h finds every pair within dMax + gap).
std::vector<std::uint8_t> airborneFlags(std::span<const Eigen::Vector3d> pos,
                                        std::span<const double> d, double R, double gap) {
  const std::size_t n = pos.size();
  std::vector<std::uint8_t> flying(n, 0);
  const double dMax = *std::max_element(d.begin(), d.end());
  const BeadCells cells(pos, R, dMax + gap);  // the largest centre distance of a pair within the gap
  for (std::size_t p = 0; p < n; ++p) {
    const double r = 0.5 * d[p];
    if (R - pos[p].head<2>().norm() - r < gap) continue;  // near the cylinder wall
    bool clear = true;
    cells.forNeighbours(p, [&](std::size_t q) {
      const double limit = r + 0.5 * d[q] + gap;
      clear = (pos[q] - pos[p]).squaredNorm() >= limit * limit;
      return clear;
    });
    flying[p] = clear ? 1 : 0;
  }
  return flying;
}

struct Fit {
  double slope = kNaN, slopeSE = kNaN;
  int n = 0;
};

// Least-squares line w = a + b u; the slope's standard error from the residuals (n - 2 dof).
Fit fitSlope(const std::vector<double>& u, const std::vector<double>& w) {
  Fit f;
  f.n = static_cast<int>(u.size());
  if (f.n < 3) return f;
  double mu = 0, mw = 0;
  for (int i = 0; i < f.n; ++i) {
    mu += u[i];
    mw += w[i];
  }
  mu /= f.n;
  mw /= f.n;
  double suu = 0, suw = 0;
  for (int i = 0; i < f.n; ++i) {
    suu += (u[i] - mu) * (u[i] - mu);
    suw += (u[i] - mu) * (w[i] - mw);
  }
  if (!(suu > 0)) return f;
  f.slope = suw / suu;
  double ss = 0;
  for (int i = 0; i < f.n; ++i) {
    const double r = w[i] - mw - f.slope * (u[i] - mu);
    ss += r * r;
  }
  f.slopeSE = std::sqrt(ss / (f.n - 2) / suu);
  return f;
}

}  // namespace

RegimeFrame measureRegimeFrame(std::span<const Eigen::Vector3d> position,
                               std::span<const Eigen::Vector3d> velocity,
                               std::span<const double> diameter_m, double drumRadius_m,
                               double omega_radps, const RegimeMeasureParams& params) {
  constexpr const char* where = "measureRegimeFrame";
  detail::requireSameSize(where, "velocity", velocity.size(), position.size());
  detail::requireSameSize(where, "diameter_m", diameter_m.size(), position.size());
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  if (!std::isfinite(omega_radps)) {
    throw std::invalid_argument(std::string(where) + ": omega_radps = " + detail::num(omega_radps) +
                                ", must be finite");
  }
  detail::requireNonNegative(where, "RegimeMeasureParams.gap_m", params.gap_m);
  detail::requirePositive(where, "RegimeMeasureParams.gravity_mps2", params.gravity_mps2);
  detail::requireNonNegative(where, "RegimeMeasureParams.restSpeedFactor", params.restSpeedFactor);
  detail::requireInRange(where, "RegimeMeasureParams.chordFraction", params.chordFraction,
                         std::numeric_limits<double>::min(), 1.0);
  detail::requireInRange(where, "RegimeMeasureParams.binWidth_m", params.binWidth_m, 0.0,
                         drumRadius_m);

  RegimeFrame out;
  out.thirdAngle_deg = {kNaN, kNaN, kNaN};
  out.thirdAngleSE_deg = {kNaN, kNaN, kNaN};
  const std::size_t n = position.size();
  if (n == 0) {
    out.airborne = out.flowing = out.carried = out.bend_deg = out.flowSpeed_mps = kNaN;
    return out;
  }
  const double R = drumRadius_m;
  double dMin = diameter_m[0], dSum = 0;
  for (double d : diameter_m) {
    if (!(d > 0) || !std::isfinite(d)) {
      throw std::invalid_argument(std::string(where) + ": diameter_m holds " + detail::num(d) +
                                  ", every diameter must be finite and > 0");
    }
    dMin = std::min(dMin, d);
    dSum += d;
  }
  const double gap = params.gap_m > 0 ? params.gap_m : dMin;
  out.flowSpeed_mps = std::max(std::abs(omega_radps) * R,
                               params.restSpeedFactor * std::sqrt(params.gravity_mps2 * dMin));

  const std::vector<std::uint8_t> flying = airborneFlags(position, diameter_m, R, gap);
  std::size_t nFlying = 0, nFlowing = 0, nCarried = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const Eigen::Vector3d& x = position[p];
    const Eigen::Vector3d solid(-omega_radps * x.y(), omega_radps * x.x(), 0.0);
    const bool flows = (velocity[p] - solid).norm() > out.flowSpeed_mps;
    nFlying += flying[p];
    nFlowing += flows ? 1 : 0;
    if (x.x() < 0 && x.y() > 0 && !flying[p] && !flows) ++nCarried;
  }
  out.airborne = static_cast<double>(nFlying) / n;
  out.flowing = static_cast<double>(nFlowing) / n;
  out.carried = static_cast<double>(nCarried) / n;

  // Bend: surface points in the frame of the fitted surface line, three line fits.
  out.bend_deg = kNaN;
  const double bin = params.binWidth_m > 0 ? params.binWidth_m : dSum / n;
  std::vector<Eigen::Vector2d> xy(n);
  for (std::size_t p = 0; p < n; ++p) xy[p] = position[p].head<2>();
  ReposeParams reposeParams = params.repose;
  reposeParams.binWidth_m = std::min(reposeParams.binWidth_m, R);
  const ReposeResult line = reposeAngle(xy, diameter_m, R, reposeParams);
  if (!std::isfinite(line.angle_deg)) return out;
  const double theta = line.angle_deg / kDeg;
  const double c = std::cos(theta), s = std::sin(theta);
  const double halfChord = std::sqrt(std::max(R * R - line.distance_m * line.distance_m, 0.0));
  const double uMax = params.chordFraction * halfChord;
  const int nBins = std::max(3, static_cast<int>(std::ceil(2 * uMax / bin)));
  const double width = 2 * uMax / nBins;
  std::vector<double> topW(nBins, -std::numeric_limits<double>::infinity()), topU(nBins, 0);
  for (std::size_t p = 0; p < n; ++p) {
    if (flying[p]) continue;
    const double u = c * xy[p].x() + s * xy[p].y();
    if (std::abs(u) > uMax) continue;
    const double w = -s * xy[p].x() + c * xy[p].y() + 0.5 * diameter_m[p];
    const int b = std::clamp(static_cast<int>((u + uMax) / width), 0, nBins - 1);
    if (w > topW[b]) {
      topW[b] = w;
      topU[b] = u;
    }
  }
  std::array<std::vector<double>, 3> u3, w3;
  for (int b = 0; b < nBins; ++b) {
    if (!std::isfinite(topW[b])) continue;
    const int third = std::clamp(static_cast<int>((topU[b] + uMax) / (2 * uMax / 3)), 0, 2);
    u3[third].push_back(topU[b]);
    w3[third].push_back(topW[b]);
  }
  bool all = true;
  for (int t = 0; t < 3; ++t) {
    const Fit f = fitSlope(u3[t], w3[t]);
    out.surfacePoints += f.n;
    if (!std::isfinite(f.slope)) {
      all = false;
      continue;
    }
    out.thirdAngle_deg[t] = line.angle_deg + std::atan(f.slope) * kDeg;
    out.thirdAngleSE_deg[t] = f.slopeSE / (1 + f.slope * f.slope) * kDeg;  // d atan(b) / db
  }
  if (all) {
    const auto [lo, hi] = std::minmax_element(out.thirdAngle_deg.begin(), out.thirdAngle_deg.end());
    out.bend_deg = *hi - *lo;
  }
  return out;
}

RegimeResult classifyRegime(std::span<const RegimeFrame> frames, double omega_radps,
                            const RegimeCriteria& k, double freeFlightFraction) {
  constexpr const char* where = "classifyRegime";
  if (!std::isfinite(omega_radps)) {
    throw std::invalid_argument(std::string(where) + ": omega_radps = " + detail::num(omega_radps) +
                                ", must be finite");
  }
  detail::requireInRange(where, "RegimeCriteria.carriedMin", k.carriedMin, 0.0, 1.0);
  detail::requireInRange(where, "RegimeCriteria.airborneMin", k.airborneMin, 0.0, 1.0);
  if (std::isfinite(freeFlightFraction))
    detail::requireInRange(where, "RegimeCriteria.freeFlightMin", k.freeFlightMin, 0.0, 1.0);
  detail::requireInRange(where, "RegimeCriteria.restFlowingMax", k.restFlowingMax, 0.0, 1.0);
  detail::requireInRange(where, "RegimeCriteria.restFractionMin", k.restFractionMin, 0.0, 1.0);
  detail::requireNonNegative(where, "RegimeCriteria.bendMin_deg", k.bendMin_deg);
  detail::requireNonNegative(where, "RegimeCriteria.bendNoiseFactor", k.bendNoiseFactor);

  RegimeResult r;
  r.fromFreeFlight = std::isfinite(freeFlightFraction);
  r.freeFlight = freeFlightFraction;
  r.thirdAngle_deg = {kNaN, kNaN, kNaN};
  r.airborne = r.flowing = r.carried = r.restFraction = r.bend_deg = r.bendNoise_deg = kNaN;
  std::array<double, 3> angleSum{0, 0, 0}, angleSquares{0, 0, 0}, seSquares{0, 0, 0};
  double airborne = 0, flowing = 0, carried = 0;
  int rest = 0;
  for (const RegimeFrame& f : frames) {
    if (!std::isfinite(f.airborne) || !std::isfinite(f.flowing) || !std::isfinite(f.carried))
      continue;  // an empty frame
    ++r.frames;
    airborne += f.airborne;
    flowing += f.flowing;
    carried += f.carried;
    if (f.flowing < k.restFlowingMax) ++rest;
    bool all = true;
    for (int t = 0; t < 3; ++t)
      all = all && std::isfinite(f.thirdAngle_deg[t]) && std::isfinite(f.thirdAngleSE_deg[t]);
    if (!all) continue;
    ++r.bendFrames;
    for (int t = 0; t < 3; ++t) {
      angleSum[t] += f.thirdAngle_deg[t];
      angleSquares[t] += f.thirdAngle_deg[t] * f.thirdAngle_deg[t];
      seSquares[t] += f.thirdAngleSE_deg[t] * f.thirdAngleSE_deg[t];
    }
  }
  if (r.frames > 0) {
    r.airborne = airborne / r.frames;
    r.flowing = flowing / r.frames;
    r.carried = carried / r.frames;
    r.restFraction = static_cast<double>(rest) / r.frames;
  }
  if (r.bendFrames > 0) {
    const int nf = r.bendFrames;
    std::array<double, 3> se{};  // standard error of each mean angle
    int lo = 0, hi = 0;
    for (int t = 0; t < 3; ++t) {
      r.thirdAngle_deg[t] = angleSum[t] / nf;
      if (r.thirdAngle_deg[t] < r.thirdAngle_deg[lo]) lo = t;
      if (r.thirdAngle_deg[t] > r.thirdAngle_deg[hi]) hi = t;
      se[t] = std::sqrt(seSquares[t]) / nf;  // from the fits' residuals
      if (nf >= 3) {                         // from the scatter between frames
        const double var = std::max(
            (angleSquares[t] - nf * r.thirdAngle_deg[t] * r.thirdAngle_deg[t]) / (nf - 1), 0.0);
        se[t] = std::max(se[t], std::sqrt(var / nf));
      }
    }
    r.bend_deg = r.thirdAngle_deg[hi] - r.thirdAngle_deg[lo];
    r.bendNoise_deg = std::sqrt(se[hi] * se[hi] + se[lo] * se[lo]);
  }

  if (omega_radps == 0)
    r.regime = "static";
  else if (r.frames == 0)
    r.regime = "unknown";
  else if (r.carried > k.carriedMin)
    r.regime = "centrifuging";
  else if (r.fromFreeFlight ? freeFlightFraction > k.freeFlightMin : r.airborne > k.airborneMin)
    r.regime = "cataracting";
  else if (r.restFraction > k.restFractionMin)
    r.regime = "slumping";
  else if (r.bend_deg - k.bendNoiseFactor * r.bendNoise_deg > k.bendMin_deg)
    r.regime = "cascading";
  else if (r.bend_deg + k.bendNoiseFactor * r.bendNoise_deg < k.bendMin_deg)
    r.regime = "rolling";
  else
    r.regime = "rolling or cascading";  // the surface's shape not resolved either way
  return r;
}

}  // namespace drumseg::analysis
