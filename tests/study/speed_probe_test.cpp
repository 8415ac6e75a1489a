// The cost estimate's speed probe: one rate per run, measured on the run's own beads turning,
// stored per run id and reused until asked again; a run's estimate is its particle-steps over
// its rate.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "study/plan.h"
#include "study/runner.h"
#include "test_util.h"

namespace drumseg::study {
namespace {

using testing::readText;
using testing::ScratchDir;
using testing::writeText;

// A tiny probe study in d: an 8 mm drum, half a revolution, the given run keys and speeds.
std::string probeStudy(const ScratchDir& d, const std::string& extraRunKeys, const std::string& rpms) {
  writeText(d.file("p.yaml"),
            "study: p\ndrum: {radius_m: 0.008, length_m: 0.003}\nintegration: {threads: 1, max_overlap_fraction: 0.5}\n"
            "fill: {seed: 3, max_settle_time_s: 0.3}\nrun: {revolutions: 0.5, frames_per_revolution: 10" +
                extraRunKeys + "}\nmatrix:\n  drum.rpm: [" + rpms + "]\n");
  return d.file("p.yaml");
}

// The rate engine_speed.txt stores for a run.
double storedRate(const std::string& stored, const RunSpec& r) {
  const auto at = stored.find("run_" + r.id + " ");
  EXPECT_NE(at, std::string::npos) << stored;
  return std::stod(stored.substr(at + r.id.size() + 5));
}

TEST(SpeedProbe, EachRunGetsItsOwnRateStoredAndReused) {
  ScratchDir d("speed_probe");
  const std::string study = probeStudy(d, "", "10, 60");
  std::ostringstream log;
  PlanOptions opt;
  opt.drumsegPath = "/bin/false";
  const PlanResult a = planStudy(study, d.path() / "out", opt, log);
  EXPECT_NE(log.str().find("probing the engine's speed"), std::string::npos) << log.str();
  ASSERT_EQ(a.cost.runSeconds.size(), 2u);
  const std::string stored = readText((a.outDir / "engine_speed.txt").string());
  for (const RunSpec& r : a.study.runs) {
    const double s = a.cost.runSeconds.at(r.id);
    const auto [nBig, nSmall] = beadCounts(r.sim, r.fill);
    // The stored rate gives back the estimate: particle-steps / rate.
    const double rate = storedRate(stored, r);
    EXPECT_GT(rate, 1e5);  // a few hundred beads on any core of this decade
    EXPECT_NEAR(s, (nBig + nSmall) * static_cast<double>(frameSchedule(r).totalSteps()) / rate, 1e-12 * s);
  }
  // Planned again: the stored probe, nothing measured.
  std::ostringstream again;
  const PlanResult b = planStudy(study, d.path() / "out", opt, again);
  EXPECT_EQ(again.str().find("probing"), std::string::npos) << again.str();
  EXPECT_EQ(b.cost.speedSource.rfind("probed on each run's beads, ", 0), 0u) << b.cost.speedSource;
  EXPECT_NEAR(b.cost.coreHours(), a.cost.coreHours(), 1e-6 * a.cost.coreHours());
}

// Probed two at once (make -j2): the file says so, and an estimate for another job count is
// probed again, since runs that share the machine go at other speeds.
TEST(SpeedProbe, ProbesRunAsManyAtOnceAsTheRunsWill) {
  ScratchDir d("speed_probe_jobs");
  const std::string study = probeStudy(d, "", "10, 30, 60");
  PlanOptions opt;
  opt.drumsegPath = "/bin/false";
  opt.jobs = 2;
  std::ostringstream log;
  const PlanResult a = planStudy(study, d.path() / "out", opt, log);
  EXPECT_NE(log.str().find("2 at once as make -j2 runs them"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("wall with make -j2"), std::string::npos) << log.str();
  EXPECT_EQ(a.cost.jobs, 2);
  EXPECT_NE(readText((a.outDir / "engine_speed.txt").string()).find("\nconcurrent 2\n"), std::string::npos);
  for (const RunSpec& r : a.study.runs) EXPECT_GT(a.cost.runSeconds.at(r.id), 0.0) << r.label;
  opt.jobs = 1;
  std::ostringstream again;
  planStudy(study, d.path() / "out", opt, again);
  EXPECT_NE(again.str().find("1 at once"), std::string::npos) << again.str();
}

// Replicates of a case share the mean of their probes: their estimates differ only by their
// particle-steps.
TEST(SpeedProbe, ReplicatesOfACaseShareTheirMeanRate) {
  ScratchDir d("speed_probe_replicates");
  const std::string study = probeStudy(d, ", replicates: 2", "10, 60");
  PlanOptions opt;
  opt.drumsegPath = "/bin/false";
  opt.jobs = 1;
  std::ostringstream log;
  const PlanResult a = planStudy(study, d.path() / "out", opt, log);
  ASSERT_EQ(a.study.runs.size(), 4u);
  const std::string stored = readText((a.outDir / "engine_speed.txt").string());
  for (std::size_t c = 0; c < 2; ++c) {
    const RunSpec &r1 = a.study.runs[2 * c], &r2 = a.study.runs[2 * c + 1];
    ASSERT_EQ(r1.caseLabel, r2.caseLabel);
    const double mean = 0.5 * (storedRate(stored, r1) + storedRate(stored, r2));
    for (const RunSpec* r : {&r1, &r2}) {
      const auto [nBig, nSmall] = beadCounts(r->sim, r->fill);
      const double work = (nBig + nSmall) * static_cast<double>(frameSchedule(*r).totalSteps());
      EXPECT_NEAR(a.cost.runSeconds.at(r->id), work / mean, 1e-12 * work / mean) << r->label;
    }
  }
}

}  // namespace
}  // namespace drumseg::study
