// The analysis of one run (`drumseg analyze`, study/analysis_steps/analyze.cpp) as a list of steps. Each step
// computes one idea from the frames of run.h5, writes its part of analysis.h5 (its group, and
// its CSV table beside it) and reads that part back into RunAnalysis; analyzeRun and
// readRunAnalysis walk the list, analysisSteps(), in the order of analysis.h5:
//   run_step.cpp           /            settings, drum and bed as attributes of the root
//   mixing_step.cpp        lacey/       Lacey indices over the grid offsets, per frame (the
//                                       group and lacey.csv also hold the repose and core series)
//   repose_step.cpp        (summary)    repose angle per frame, its steady-state mean and spread
//   field_steps.cpp        fields/      steady-state velocity and granular temperature on a grid
//                          profile/     the same along the line normal to the mean surface
//   radial_step.cpp        radial/      small-bead fraction in rings, core index per frame
//   petals_step.cpp        petals/      petals / sun pattern of the steady state
//   free_flight_step.cpp   free_flight/ beads in ballistic flight over the burst after the run
//   regime_step.cpp        regime/      measured flow regime per steady-state frame
//   steady_state_step.cpp  (summary)    when the bulk index settles
//   baseline_step.cpp      baseline/    the fill's indices at t = 0, the shuffled-label control
//   overlap_step.cpp       overlap/     how deep the beads pressed: largest and 99.9th percentile
//   summary_step.cpp       summary/     the run's summary row
// The frames are read twice: every frame, positions (addFrame), then the steady-state frames
// with their velocities (addSteadyFrame; skipped when the run has none). A step's state lives
// in its object, made fresh for each run. Internal to the study library.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "study/analysis/repose.h"
#include "study/analysis_steps/analyze.h"
#include "study/storage/h5.h"
#include "study/storage/run_file.h"

namespace drumseg::study::analysis_steps {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What several steps need of the run: its reader and metadata, the beads, the steady window.
struct AnalysisContext {
  // Opens runH5 and checks what every step relies on (frames, drum size, two bead kinds).
  AnalysisContext(const std::filesystem::path& runH5, const AnalysisSettings& settings,
                  const std::filesystem::path& outDir);
  AnalysisContext(const AnalysisContext&) = delete;
  AnalysisContext& operator=(const AnalysisContext&) = delete;

  const RunMeta& meta() const { return reader.meta(); }

  std::filesystem::path runH5, outDir;  // outDir: where analysis.h5 and the CSVs go
  const AnalysisSettings& settings;
  RunFileReader reader;
  std::size_t frames = 0, particles = 0;
  double radius_m = 0, length_m = 0;
  std::vector<double> diameter_m;           // per particle
  std::vector<std::uint8_t> isSmall;        // per particle: 1 for species 1
  double smallDiameter_m = 0;               // the mixing indices' reference diameter
  std::vector<double> revolutions, time_s;  // per frame
  std::vector<double> drumAngle_rad;        // per frame (observable, else 2 pi revolutions)
  // The last settings.steadyStateRevolutions revolutions, at most the second half of the run.
  std::size_t steadyFirstFrame = 0;
  // Surface columns scale with the drum (4 mm in the paper's R = 100 mm drum), so that a small
  // drum still has enough columns in the central part of its chord.
  analysis::ReposeParams repose;
  double fieldCellSize_m = 0;  // settings.fieldCellSize_m, or R / 20 (>= 4 mm)
  double gravity_mps2 = 9.81;  // the run's, where it states one
  double omega_radps = 0;      // drum speed, counter-clockwise seen from +z
};

// One frame of the first pass.
struct Frame {
  std::size_t index = 0;
  const FrameState& state;
  const std::vector<Eigen::Vector2d>& xy;  // positions on the cross-section (x, y)
};

class AnalysisStep {
 public:
  virtual ~AnalysisStep() = default;
  // Before the frames: accumulators sized to the drum, RunAnalysis fields known at once.
  virtual void begin(const AnalysisContext&, RunAnalysis&) {}
  // Each frame, in order (first pass).
  virtual void addFrame(const AnalysisContext&, const Frame&, RunAnalysis&) {}
  // After the first pass, before the second.
  virtual void endFrames(const AnalysisContext&, RunAnalysis&) {}
  // Each steady-state frame with its velocities (second pass).
  virtual void addSteadyFrame(const AnalysisContext&, const FrameState&, RunAnalysis&) {}
  // After both passes: the results and the step's share of the summary row.
  virtual void finish(const AnalysisContext&, RunAnalysis&) {}
  // Its part of analysis.h5 (root: the file's root group) and its CSV tables in ctx.outDir.
  virtual void write(const AnalysisContext&, const RunAnalysis&, hid_t) const {}
  virtual void writeTables(const AnalysisContext&, const RunAnalysis&) const {}
  // Reads that part back; the steps read in the list's order.
  virtual void read(hid_t, RunAnalysis&) const {}
};

using StepList = std::vector<std::unique_ptr<AnalysisStep>>;

// The steps, fresh, in the order of analysis.h5 (steps.cpp).
StepList analysisSteps();

std::unique_ptr<AnalysisStep> makeRunStep();
std::unique_ptr<AnalysisStep> makeMixingStep();
std::unique_ptr<AnalysisStep> makeReposeStep();
std::unique_ptr<AnalysisStep> makeFieldStep();
std::unique_ptr<AnalysisStep> makeProfileStep();
std::unique_ptr<AnalysisStep> makeImpingingStep();
std::unique_ptr<AnalysisStep> makeRadialStep();
std::unique_ptr<AnalysisStep> makePetalsStep();
std::unique_ptr<AnalysisStep> makeFreeFlightStep();
std::unique_ptr<AnalysisStep> makeRegimeStep();
std::unique_ptr<AnalysisStep> makeSteadyStateStep();
std::unique_ptr<AnalysisStep> makeBaselineStep();
std::unique_ptr<AnalysisStep> makeOverlapStep();
std::unique_ptr<AnalysisStep> makeSummaryStep();

// Mean of values[first..] skipping NaN; NaN when first is past the end.
double tailMean(const std::vector<double>& v, std::size_t first);
// v with 9 significant digits for the CSV tables; empty when not finite (undefined).
std::string fmt(double v);
// v for a person reading the log: 4 significant digits, "undefined" when not finite.
std::string shown(double v);
// A CSV table of number columns (fmt), as many rows as its shortest column, written atomically.
struct CsvColumn {
  const char* name;
  std::span<const double> values;
};
void writeColumnsCsv(const std::filesystem::path& path, const std::vector<CsvColumn>& columns);
// An attribute that files written before it lack: `fallback` there.
double optionalAttribute(hid_t object, const char* name, double fallback = kNaN);

}  // namespace drumseg::study::analysis_steps
