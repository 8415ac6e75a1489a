// Time series of per-frame numbers (mixing index, repose angle): summary statistics and the
// time at which the series reaches its steady state.
#pragma once

#include <span>

namespace drumseg::analysis {

struct SeriesStats {
  double mean = 0;    // NaN for an empty range
  double stddev = 0;  // sample standard deviation (n - 1); 0 for a single value
  double min = 0, max = 0;
  int count = 0;
};

// Statistics of values[first..end), NaN entries skipped. Throws if first > values.size().
SeriesStats seriesStats(std::span<const double> values, std::size_t first = 0);

// Steady state: the final level is the mean of the last tailFraction of the samples; the band
// around it is +/- max(minBand, nSigma * stddev of that tail). The steady state starts at the
// first sample after which every later sample stays inside the band, and it must start before
// the tail: a series that enters the band only within the tail that defines it has not been
// seen to stay there (the run ended first), so it has no steady state.
struct SteadyStateParams {
  double tailFraction = 0.25;  // share of the series (at its end) that defines the final level,
                               // (0, 1]
  double nSigma = 3.0;         // band half-width in tail standard deviations, >= 0
  double minBand = 0.01;       // smallest band half-width, in the series' units, >= 0
};

struct SteadyState {
  bool reached = false;  // false: the band is entered only within the tail, the last sample
                         // lies outside it, or < 2 samples
  std::size_t index = 0;   // first sample of the steady state
  double time = 0;         // times[index], in the units of `times` (s or revolutions)
  double finalMean = 0;    // mean of the tail
  double finalStddev = 0;  // standard deviation of the tail
  double band = 0;         // band half-width used
};

// times and values: one entry per frame, times increasing. Throws std::invalid_argument for
// mismatched sizes or parameters out of range.
SteadyState steadyState(std::span<const double> times, std::span<const double> values,
                        const SteadyStateParams& params = {});

}  // namespace drumseg::analysis
