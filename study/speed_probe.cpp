#include "study/speed_probe.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "engine/simulation.h"

namespace drumseg::study {

namespace {

constexpr double kProbeRadius_m = 0.02;    // the largest drum the probe fills
constexpr double kProbeSettle_s = 0.3;     // settling cap of each fill phase
constexpr std::int64_t kWarmupSteps = 2000;
constexpr std::int64_t kTimedSteps = 2000;

SimParams probeParams(const RunSpec& run) {
  SimParams p = run.sim;
  p.drum.radius_m = std::min(run.sim.drum.radius_m, kProbeRadius_m);
  p.drum.rpm = 0.0;
  p.integration.threads = 1;
  return p;
}

// The run's speed in the probe drum at the same Froude number (omega^2 R constant).
double probeRpm(const RunSpec& run, const SimParams& p) {
  return run.sim.drum.rpm * std::sqrt(run.sim.drum.radius_m / p.drum.radius_m);
}

}  // namespace

std::map<std::string, double> probeRunSpeeds(const StudySpec& study, std::ostream& log) {
  std::map<std::string, double> rates;
  for (const RunSpec* bed : study.beds()) {
    const SimParams p = probeParams(*bed);
    Simulation filled(p);
    FillParams fill = bed->fill;
    fill.maxSettleTime_s = std::min(fill.maxSettleTime_s, kProbeSettle_s);
    fillDrum(filled, fill);
    const std::vector<std::uint8_t> state = filled.checkpoint();
    for (const RunSpec& run : study.runs) {
      if (run.bedId != bed->bedId) continue;
      Simulation sim(p);
      sim.restore(state);
      sim.setRpm(probeRpm(run, p));
      Health h = sim.step(kWarmupSteps);
      const auto t0 = std::chrono::steady_clock::now();
      if (h.ok()) h = sim.step(kTimedSteps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!h.ok()) throw std::runtime_error("engine speed probe of run " + run.id + " failed: " + h.message);
      rates[run.id] = static_cast<double>(sim.particleCount()) * static_cast<double>(kTimedSteps) / wall;
      log << "  speed probe " << run.label << ": " << sim.particleCount() << " beads in a "
          << 2000 * p.drum.radius_m << " mm drum at " << probeRpm(run, p) << " rpm, " << rates[run.id]
          << " particle-steps/s\n";
    }
  }
  return rates;
}

}  // namespace drumseg::study
