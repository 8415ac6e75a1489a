#include "study/analysis/series.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "study/analysis/check.h"

namespace drumseg::analysis {

SeriesStats seriesStats(std::span<const double> values, std::size_t first) {
  if (first > values.size()) {
    throw std::invalid_argument("seriesStats: first = " + std::to_string(first) +
                                " beyond the " + std::to_string(values.size()) + " values");
  }
  SeriesStats s;
  double sum = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  for (std::size_t i = first; i < values.size(); ++i) {
    if (std::isnan(values[i])) continue;
    sum += values[i];
    s.min = std::min(s.min, values[i]);
    s.max = std::max(s.max, values[i]);
    ++s.count;
  }
  if (s.count == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan, 0};
  }
  s.mean = sum / s.count;
  double ss = 0;
  for (std::size_t i = first; i < values.size(); ++i)
    if (!std::isnan(values[i])) ss += (values[i] - s.mean) * (values[i] - s.mean);
  s.stddev = s.count > 1 ? std::sqrt(ss / (s.count - 1)) : 0.0;
  return s;
}

SteadyState steadyState(std::span<const double> times, std::span<const double> values,
                        const SteadyStateParams& params) {
  constexpr const char* where = "steadyState";
  detail::requireSameSize(where, "values", values.size(), times.size());
  detail::requireInRange(where, "SteadyStateParams.tailFraction", params.tailFraction,
                         std::numeric_limits<double>::min(), 1.0);
  detail::requireNonNegative(where, "SteadyStateParams.nSigma", params.nSigma);
  detail::requireNonNegative(where, "SteadyStateParams.minBand", params.minBand);
  SteadyState out;
  const std::size_t n = values.size();
  if (n < 2) return out;
  const std::size_t tail =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(params.tailFraction * n)));
  const SeriesStats st = seriesStats(values, n - std::min(tail, n));
  out.finalMean = st.mean;
  out.finalStddev = st.stddev;
  out.band = std::max(params.minBand, params.nSigma * st.stddev);
  // Walk back from the end while samples stay in the band.
  std::size_t i = n;
  while (i > 0 && std::abs(values[i - 1] - out.finalMean) <= out.band) --i;
  if (i == n) return out;  // the last sample is outside
  // Settled only inside the tail that defines the level: the run ended before the level was
  // seen to hold (a level measured from the run's own end is always "reached" at its end).
  if (i > n - std::min(tail, n)) return out;
  out.reached = true;
  out.index = i;
  out.time = times[i];
  return out;
}

}  // namespace drumseg::analysis
