// The standard speed case; see benchmark.h.
#include "engine/benchmark.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "engine/simulation_access.h"

namespace drumseg {

SimParams benchParams(const BenchSettings& s, int threads) {
  SimParams p;
  p.drum.radius_m = 0.5 * s.drumDiameter_m;
  p.drum.length_m = s.drumLength_m;
  p.drum.rpm = 0.0;
  p.contact.kn_Npm = s.kn_Npm;
  p.contact.kt_Npm = 2.0 / 7.0 * s.kn_Npm;
  p.integration.dt_s = s.dt_s;
  p.integration.threads = threads;
  return p;
}

FillParams benchFill(const BenchSettings& s) {
  FillParams f;
  f.volumeRatio = s.volumeRatio;
  f.packingFraction = s.packingFraction;
  f.seed = s.seed;
  f.maxSettleTime_s = s.maxSettleTime_s;
  return f;
}

std::vector<std::uint8_t> settleBenchBed(const BenchSettings& s, int threads,
                                         const std::function<void(const std::string&)>& progress) {
  Simulation sim(benchParams(s, threads));
  const FillReport r = fillDrum(sim, benchFill(s), progress);
  if (progress) {
    std::ostringstream m;
    m << "bench bed: " << r.nBig << " big + " << r.nSmall << " small, fill " << r.fillFraction
      << ", packing " << r.packingFraction << ", settled in " << r.settleTime_s << " s simulated";
    progress(m.str());
  }
  return sim.checkpoint();
}

BenchResult runBenchmark(const BenchSettings& s, const std::vector<std::uint8_t>& settledBed,
                         int threads, const std::function<void(const std::string&)>& progress) {
  Simulation sim(benchParams(s, threads));
  sim.restore(settledBed);
  sim.setRpm(s.rpm);
  Health h = sim.step(s.warmupSteps);
  if (!h.ok()) throw std::runtime_error("bench warm-up: " + h.message);
  const std::int64_t rebuilds0 = SimulationAccess::rebuildCount(sim);
  const double rebuildSeconds0 = SimulationAccess::rebuildSeconds(sim);
  const double n = static_cast<double>(sim.particleCount());
  std::vector<double> pieceRates;
  const auto t0 = std::chrono::steady_clock::now();
  if (s.pieceSteps > 0) {
    for (std::int64_t done = 0; done < s.timedSteps && h.ok();) {
      const std::int64_t k = std::min(s.pieceSteps, s.timedSteps - done);
      const auto a = std::chrono::steady_clock::now();
      h = sim.step(k);
      pieceRates.push_back(n * static_cast<double>(k) /
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      done += k;
    }
  } else {
    h = sim.step(s.timedSteps);
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!h.ok()) throw std::runtime_error("bench: " + h.message);
  BenchResult r;
  r.threads = sim.threads();
  r.particles = sim.particleCount();
  r.steps = s.timedSteps;
  r.wall_s = std::chrono::duration<double>(t1 - t0).count();
  r.particleSteps_per_s = static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.wall_s;
  r.bytesPerParticle = static_cast<double>(sim.memoryBytes()) / static_cast<double>(r.particles);
  r.rebuilds = SimulationAccess::rebuildCount(sim) - rebuilds0;
  r.rebuild_s = SimulationAccess::rebuildSeconds(sim) - rebuildSeconds0;
  if (!pieceRates.empty()) {
    std::sort(pieceRates.begin(), pieceRates.end());
    r.pieceMedian_per_s = pieceRates[pieceRates.size() / 2];
    r.pieceFastTenth_per_s = pieceRates[pieceRates.size() * 9 / 10];
  }
  r.neighboursPerParticle = static_cast<double>(SimulationAccess::neighbourEntries(sim)) /
                            static_cast<double>(r.particles);
  if (progress) {
    std::ostringstream m;
    m.precision(4);
    m << r.threads << " thread(s): " << r.particleSteps_per_s << " particle-steps/s, " << r.particles
      << " particles, " << r.steps << " steps in " << r.wall_s << " s, " << r.rebuilds
      << " rebuilds, " << r.neighboursPerParticle << " neighbours per particle, "
      << r.bytesPerParticle << " bytes per particle";
    progress(m.str());
  }
  return r;
}

namespace {
// The middle value, or the mean of the two middle values.
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 == 1 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}
}  // namespace

std::vector<BenchRoundsSummary> summarizeRounds(const std::vector<std::vector<double>>& rates) {
  if (rates.empty() || rates[0].empty()) throw std::invalid_argument("summarizeRounds: no rounds");
  const std::size_t counts = rates[0].size();
  for (const auto& round : rates) {
    if (round.size() != counts) throw std::invalid_argument("summarizeRounds: rounds of different sizes");
    for (double r : round)
      if (!(r > 0.0)) throw std::invalid_argument("summarizeRounds: a rate that is not positive");
  }
  std::vector<BenchRoundsSummary> out(counts);
  for (std::size_t c = 0; c < counts; ++c) {
    std::vector<double> rate, speedup;
    for (const auto& round : rates) {
      rate.push_back(round[c]);
      speedup.push_back(round[c] / round[0]);
    }
    BenchRoundsSummary& s = out[c];
    s.median_per_s = median(rate);
    s.lowest_per_s = *std::min_element(rate.begin(), rate.end());
    s.highest_per_s = *std::max_element(rate.begin(), rate.end());
    s.medianSpeedup = median(speedup);
    s.lowestSpeedup = *std::min_element(speedup.begin(), speedup.end());
    s.highestSpeedup = *std::max_element(speedup.begin(), speedup.end());
  }
  return out;
}

double streamBandwidth_GBps(int threads, std::size_t mib) {
  const std::int64_t n = static_cast<std::int64_t>(mib * (std::size_t{1} << 20) / sizeof(double));
  if (n < 1 || threads < 1) throw std::invalid_argument("streamBandwidth_GBps: needs threads >= 1 and mib >= 1");
  // Uninitialised, so that the first touch is by the threads that stream them.
  const std::unique_ptr<double[]> aOwner(new double[n]), bOwner(new double[n]);
  double* a = aOwner.get();
  double* b = bOwner.get();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < n; ++i) {
    a[i] = 1.0;
    b[i] = 2.0;
  }
  constexpr int kPasses = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int pass = 0; pass < kPasses; ++pass) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) a[i] = a[i] * 0.999 + b[i];
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // a converges to 2 / 0.001 = 2000 from below: a check that the loop ran and stayed finite.
  if (!(a[n / 2] > 1.0 && a[n / 2] < 2000.0)) throw std::runtime_error("streamBandwidth_GBps: wrong result");
  return kPasses * 3.0 * sizeof(double) * static_cast<double>(n) / seconds / 1e9;
}

}  // namespace drumseg
