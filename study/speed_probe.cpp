#include "study/speed_probe.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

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

namespace {

struct ProbeTask {
  const RunSpec* run = nullptr;
  const std::vector<std::uint8_t>* bedState = nullptr;
  double rate = 0;
  std::string line, error;
};

// Settled probe beds, one per bed of the study (serially: settling is not what is timed).
std::map<std::string, std::vector<std::uint8_t>> settledBeds(const StudySpec& study) {
  std::map<std::string, std::vector<std::uint8_t>> beds;
  for (const RunSpec* bed : study.beds()) {
    Simulation filled(probeParams(*bed));
    FillParams fill = bed->fill;
    fill.maxSettleTime_s = std::min(fill.maxSettleTime_s, kProbeSettle_s);
    fillDrum(filled, fill);
    beds[bed->bedId] = filled.checkpoint();
  }
  return beds;
}

void probeOne(ProbeTask& t, std::unique_ptr<Simulation>& sim) {
  const SimParams p = probeParams(*t.run);
  sim = std::make_unique<Simulation>(p);
  sim->restore(*t.bedState);
  sim->setRpm(probeRpm(*t.run, p));
  Health h = sim->step(kWarmupSteps);
  const auto t0 = std::chrono::steady_clock::now();
  if (h.ok()) h = sim->step(kTimedSteps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!h.ok()) {
    t.error = "engine speed probe of run " + t.run->id + " failed: " + h.message;
    return;
  }
  t.rate = static_cast<double>(sim->particleCount()) * static_cast<double>(kTimedSteps) / wall;
  std::ostringstream line;
  line << "  speed probe " << t.run->label << ": " << sim->particleCount() << " beads in a "
       << 2000 * p.drum.radius_m << " mm drum at " << probeRpm(*t.run, p) << " rpm, " << t.rate
       << " particle-steps/s\n";
  t.line = line.str();
}

}  // namespace

std::map<std::string, double> probeRunSpeeds(const StudySpec& study, std::ostream& log, int concurrent) {
  if (concurrent < 1) throw std::invalid_argument("probeRunSpeeds: concurrent = " + std::to_string(concurrent) + ": allowed >= 1");
  const auto beds = settledBeds(study);
  std::vector<ProbeTask> tasks;
  for (const RunSpec& run : study.runs) {
    ProbeTask t;
    t.run = &run;
    t.bedState = &beds.at(run.bedId);
    tasks.push_back(std::move(t));
  }
  std::atomic<std::size_t> next{0};
  std::atomic<int> probing{concurrent};
  auto worker = [&] {
    std::unique_ptr<Simulation> sim;
    for (std::size_t k; (k = next++) < tasks.size();) {
      try {  // an exception must not leave a thread: it is reported after the join
        probeOne(tasks[k], sim);
      } catch (const std::exception& e) {
        tasks[k].error = "engine speed probe of run " + tasks[k].run->id + " failed: " + e.what();
      }
    }
    --probing;
    // Keep loading the machine while other probes are timed, as the runs will.
    while (sim && probing.load() > 0) sim->step(100);
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < concurrent; ++w) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  std::map<std::string, double> rates;
  for (const ProbeTask& t : tasks) {
    if (!t.error.empty()) throw std::runtime_error(t.error);
    log << t.line;
    rates[t.run->id] = t.rate;
  }
  return rates;
}

}  // namespace drumseg::study
