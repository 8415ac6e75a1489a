// The standard speed case of the engine (issue 3): D = 100 mm, L = 10 mm, paper beads at
// volume ratio 1 (about 42,000 spheres), settled at rest, then 8 rpm, dt 2e-5 s, kn 80 N/m,
// kt = 2/7 kn. Scene builder shared by the bench command and the tests.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg {

struct BenchSettings {
  double drumDiameter_m = 0.1;
  double drumLength_m = 0.01;
  double volumeRatio = 1.0;        // small : big solid volume
  double packingFraction = 0.622;  // as the LAMMPS anchor: 3,951 big + 37,850 small
  double rpm = 8.0;
  double dt_s = 2e-5;
  double kn_Npm = 80.0;            // kt = 2/7 kn
  std::uint64_t seed = 1;
  double maxSettleTime_s = 1.0;    // per settling phase of fillDrum
  std::int64_t warmupSteps = 200;  // after the rotation starts, untimed
  std::int64_t timedSteps = 2000;
  // > 0: time the steps in pieces of this many and report the median and the fastest tenth of
  // the pieces' rates as well (a shared machine's slow spells show as slow pieces).
  std::int64_t pieceSteps = 0;
};

struct BenchResult {
  double particleSteps_per_s = 0;
  int threads = 0;
  std::size_t particles = 0;
  double bytesPerParticle = 0;      // engine array capacities / particles
  double wall_s = 0;                // timed loop
  std::int64_t steps = 0;           // timed steps
  std::int64_t rebuilds = 0;        // neighbour rebuilds during the timed steps
  double neighboursPerParticle = 0; // half-list entries / particles at the end
  double rebuild_s = 0;             // wall time spent in the rebuilds of the timed steps
  double pieceMedian_per_s = 0;     // with pieceSteps: median piece rate, particle-steps/s
  double pieceFastTenth_per_s = 0;  // with pieceSteps: rate of the 90th-percentile fast piece
};

SimParams benchParams(const BenchSettings& s, int threads);
FillParams benchFill(const BenchSettings& s);

// Fills and settles the bench drum; returns Simulation::checkpoint() bytes the caller may cache
// (the bed depends on the settings, not on the threads).
std::vector<std::uint8_t> settleBenchBed(const BenchSettings& s, int threads,
                                         const std::function<void(const std::string&)>& progress = {});

// Restores `settledBed`, starts the drum at s.rpm, runs the warm-up, then times s.timedSteps.
// threads = 0: all available.
BenchResult runBenchmark(const BenchSettings& s, const std::vector<std::uint8_t>& settledBed,
                         int threads, const std::function<void(const std::string&)>& progress = {});

// Rounds of the bench: each round times every thread count once on the same bed and steps, so
// one round's ratio compares runs seconds apart. rates[round][c] is the rate of thread count c
// in that round, c = 0 the reference (1 thread). Medians over the rounds are not moved by a slow
// spell of a shared host in one round; the lowest and highest show the spread.
struct BenchRoundsSummary {
  double median_per_s = 0, lowest_per_s = 0, highest_per_s = 0;
  double medianSpeedup = 0, lowestSpeedup = 0, highestSpeedup = 0;  // rate / rate of c = 0, per round
};
// One summary per thread count; throws std::invalid_argument on no rounds, ragged rounds or a
// rate that is not positive.
std::vector<BenchRoundsSummary> summarizeRounds(const std::vector<std::vector<double>>& rates);

// The machine's memory bandwidth at this moment, as the bench sees it: `threads` threads
// stream a[i] = a[i] * 0.999 + b[i] over two arrays of `mib` MiB each, 20 times; returns GB/s
// (3 doubles moved per element). On a shared host a second thread may get little of the
// bandwidth, which limits the engine's scaling; the bench prints the probe beside its runs.
double streamBandwidth_GBps(int threads, std::size_t mib = 8);

}  // namespace drumseg
