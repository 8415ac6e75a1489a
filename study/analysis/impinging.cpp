#include "study/analysis/impinging.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "study/analysis/check.h"

namespace drumseg::analysis {

ImpingingArea impingingArea(const VelocityField& f, double reference, double drumRadius_m) {
  detail::requirePositive("impingingArea", "drumRadius_m", drumRadius_m);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ImpingingArea a;
  a.areaFraction = a.relativeDensity = a.hottestContrast = kNaN;
  if (!(reference > 0) || !std::isfinite(reference)) return a;
  std::vector<double> occupied;
  double hottest = 0, impingingSamples = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const std::size_t k = f.index(i, j);
      const double T = f.temperature_m2ps2[k];
      if (!std::isfinite(T) || f.cellCentre(i, j).norm() > drumRadius_m) continue;
      occupied.push_back(static_cast<double>(f.samples[k]));
      hottest = std::max(hottest, T);
      const double meanSquared = f.vx_mps[k] * f.vx_mps[k] + f.vy_mps[k] * f.vy_mps[k];
      if (T > reference && 3 * T > meanSquared) {
        ++a.cells;
        impingingSamples += static_cast<double>(f.samples[k]);
      }
    }
  a.occupiedCells = static_cast<int>(occupied.size());
  if (occupied.empty()) return a;
  a.areaFraction = static_cast<double>(a.cells) / a.occupiedCells;
  a.hottestContrast = hottest / reference;
  std::nth_element(occupied.begin(), occupied.begin() + occupied.size() / 2, occupied.end());
  const double median = occupied[occupied.size() / 2];
  if (a.cells > 0 && median > 0) a.relativeDensity = impingingSamples / a.cells / median;
  return a;
}

}  // namespace drumseg::analysis
