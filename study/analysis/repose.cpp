#include "study/analysis/repose.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "study/analysis/check.h"

namespace drumseg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTopKeep = 16;  // highest beads kept per column for the airborne test

// The highest beads of one column, sorted by top height, highest first.
struct ColumnTop {
  std::array<double, kTopKeep> w;  // bead top, w + d/2
  std::array<double, kTopKeep> u;
  int count = 0;
  void offer(double top, double along) {
    if (count == kTopKeep && top <= w[kTopKeep - 1]) return;
    int k = (count < kTopKeep) ? count++ : kTopKeep - 1;
    while (k > 0 && w[k - 1] < top) {
      w[k] = w[k - 1];
      u[k] = u[k - 1];
      --k;
    }
    w[k] = top;
    u[k] = along;
  }
  // Index of the highest bead that is not airborne: it and the `chain` beads below it are each
  // less than maxGap apart. -1 when the kept beads hold no such chain.
  int surface(double maxGap, int chain) const {
    for (int k = 0; k + chain < count; ++k) {
      bool dense = true;
      for (int j = k; j < k + chain && dense; ++j) dense = w[j] - w[j + 1] < maxGap;
      if (dense) return k;
    }
    return -1;
  }
};

struct LineFit {
  double a = 0, b = 0, rms = 0;
  int n = 0;
};

LineFit fitLine(const std::vector<double>& u, const std::vector<double>& w) {
  LineFit f;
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
  if (suu <= 0) {
    f.n = 0;
    return f;
  }
  f.b = suw / suu;
  f.a = mw - f.b * mu;
  double ss = 0;
  for (int i = 0; i < f.n; ++i) {
    const double r = w[i] - (f.a + f.b * u[i]);
    ss += r * r;
  }
  // Perpendicular distance: vertical residual * cos(atan b).
  f.rms = std::sqrt(ss / f.n) / std::sqrt(1 + f.b * f.b);
  return f;
}

}  // namespace

ReposeParams reposeParamsForDrum(double drumRadius_m) {
  ReposeParams p;
  p.binWidth_m = std::clamp(drumRadius_m / 25.0, 1e-3, 4e-3);
  return p;
}

ReposeParams reposeParamsForFrontLayer(double drumRadius_m, double bigDiameter_m) {
  detail::requirePositive("reposeParamsForFrontLayer", "bigDiameter_m", bigDiameter_m);
  ReposeParams p = reposeParamsForDrum(drumRadius_m);
  p.maxGap_m = 2 * bigDiameter_m;
  return p;
}

ReposeResult reposeAngle(std::span<const Eigen::Vector2d> xy, std::span<const double> diameter_m,
                         double drumRadius_m, const ReposeParams& params) {
  constexpr const char* where = "reposeAngle";
  detail::requireSameSize(where, "diameter_m", diameter_m.size(), xy.size());
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  detail::requireInRange(where, "ReposeParams.binWidth_m", params.binWidth_m,
                         std::numeric_limits<double>::min(), drumRadius_m);
  detail::requireInRange(where, "ReposeParams.centralFraction", params.centralFraction,
                         std::numeric_limits<double>::min(), 1.0);
  detail::requireNonNegative(where, "ReposeParams.maxGap_m", params.maxGap_m);
  detail::requireInRange(where, "ReposeParams.iterations", params.iterations, 1, 1000);
  detail::requireInRange(where, "ReposeParams.chain", params.chain, 0, kTopKeep - 1);

  const double R = drumRadius_m;
  const int nBins = static_cast<int>(std::ceil(2 * R / params.binWidth_m));
  std::vector<ColumnTop> columns(nBins);
  std::vector<double> fitU, fitW;
  fitU.reserve(nBins);
  fitW.reserve(nBins);

  double theta = 0;          // current surface angle, rad
  double halfSpan = 0.5 * R; // first pass: the middle of the drum
  double offset = 0;         // current line: w = offset in the rotated frame
  ReposeResult result;
  result.angle_deg = kNaN;
  for (int pass = 0; pass < params.iterations; ++pass) {
    const double c = std::cos(theta), s = std::sin(theta);
    for (auto& col : columns) col.count = 0;
    for (std::size_t p = 0; p < xy.size(); ++p) {
      const double u = c * xy[p].x() + s * xy[p].y();
      const double w = -s * xy[p].x() + c * xy[p].y() + 0.5 * diameter_m[p];
      const int bin = static_cast<int>((u + R) / params.binWidth_m);
      if (bin < 0 || bin >= nBins) continue;
      columns[bin].offer(w, u);
    }
    const double uMax = params.centralFraction * halfSpan;
    fitU.clear();
    fitW.clear();
    result.profile_m.clear();
    for (int bin = 0; bin < nBins; ++bin) {
      const ColumnTop& col = columns[bin];
      if (col.count == 0) continue;
      const int k = col.surface(params.maxGap_m, params.chain);
      if (k < 0) continue;
      result.profile_m.emplace_back(c * col.u[k] - s * col.w[k], s * col.u[k] + c * col.w[k]);
      const double uCentre = -R + (bin + 0.5) * params.binWidth_m;
      if (std::abs(uCentre) > uMax) continue;
      fitU.push_back(col.u[k]);
      fitW.push_back(col.w[k]);
    }
    const LineFit fit = fitLine(fitU, fitW);
    result.binsUsed = fit.n;
    if (fit.n < 3) {
      result.angle_deg = kNaN;
      return result;
    }
    const double dTheta = std::atan(fit.b);
    theta += dTheta;
    // Distance of the fitted line from the origin, measured along its own normal.
    offset = fit.a * std::cos(dTheta);
    halfSpan = std::sqrt(std::max(R * R - offset * offset, 0.0));
    result.rmsResidual_m = fit.rms;
    if (std::abs(dTheta) < 1e-7) break;
  }
  result.angle_deg = theta * 180.0 / 3.14159265358979323846;
  result.distance_m = offset;
  result.intercept_m = offset / std::cos(theta);
  return result;
}

}  // namespace drumseg::analysis
