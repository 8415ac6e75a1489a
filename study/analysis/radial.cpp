#include "study/analysis/radial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "study/analysis/check.h"

namespace drumseg::analysis {

RadialSegregation radialSegregation(std::span<const Eigen::Vector2d> xy,
                                    std::span<const double> diameter_m,
                                    std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                    double dSmallRef_m, const RadialParams& params) {
  constexpr const char* where = "radialSegregation";
  detail::requireSameSize(where, "diameter_m", diameter_m.size(), xy.size());
  detail::requireSameSize(where, "isSmall", isSmall.size(), xy.size());
  detail::requirePositive(where, "drumRadius_m", drumRadius_m);
  // Named as the study names it: the reference is the mean small-bead diameter.
  detail::requirePositive(where, detail::kSmallReferenceName, dSmallRef_m);
  detail::requireInRange(where, "RadialParams.bins", params.bins, 1, 1e6);
  detail::requireNonNegative(where, "RadialParams.minOccupancy", params.minOccupancy);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  const int nb = params.bins;
  const double width = drumRadius_m / nb;
  const double invRef3 = 1.0 / (dSmallRef_m * dSmallRef_m * dSmallRef_m);
  RadialSegregation out;
  out.equivalents.assign(nb, 0.0);
  std::vector<double> smallEq(nb, 0.0);
  // (r, equivalents signed: > 0 small, < 0 big) for the split.
  std::vector<std::pair<double, double>> byRadius(xy.size());
  double total = 0, totalSmall = 0;
  for (std::size_t p = 0; p < xy.size(); ++p) {
    const double r = xy[p].norm();
    const double d = diameter_m[p];
    const double e = d * d * d * invRef3;
    const int b = std::min(static_cast<int>(r / width), nb - 1);
    out.equivalents[b] += e;
    total += e;
    if (isSmall[p]) {
      smallEq[b] += e;
      totalSmall += e;
    }
    byRadius[p] = {r, isSmall[p] ? e : -e};
  }
  for (int b = 0; b < nb; ++b) {
    out.rInner_m.push_back(b * width);
    out.rOuter_m.push_back((b + 1) * width);
    out.smallFraction.push_back(out.equivalents[b] > 0 && out.equivalents[b] >= params.minOccupancy
                                    ? smallEq[b] / out.equivalents[b]
                                    : kNaN);
  }
  out.overallSmallFraction = total > 0 ? totalSmall / total : kNaN;
  out.medianRadius_m = out.coreSegregation = kNaN;
  if (!(totalSmall > 0 && totalSmall < total)) return out;

  std::sort(byRadius.begin(), byRadius.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // Trapezoid rule on the step-wise Lorenz curve F(G): exact for piecewise-linear F.
  double g = 0, f = 0, area = 0;  // area = integral F dG
  for (const auto& [r, signedEq] : byRadius) {
    const double dG = std::abs(signedEq) / total;
    const double dF = signedEq > 0 ? signedEq / totalSmall : 0.0;
    area += (f + 0.5 * dF) * dG;
    if (g < 0.5 && g + dG >= 0.5) out.medianRadius_m = r;
    g += dG;
    f += dF;
  }
  const double abar = out.overallSmallFraction;
  out.coreSegregation = 2.0 * (area - 0.5) / (1.0 - abar);
  return out;
}

}  // namespace drumseg::analysis
