// Per-run summary rows (out/<study>/summary.csv) and the comparison with the paper
// (out/<study>/paper_comparison.md), from plain result numbers. Text only: the study layer
// writes the files.
#pragma once

#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace drumseg::analysis {

// One run's final numbers. NaN where a quantity was not computed (it is written as "nan").
struct RunSummary {
  std::string run;                    // run name
  double rpm = 0;                     // drum speed
  double volumeRatio = 0;             // small : big solid volume
  double froude = 0;                  // R omega^2 / g
  std::string caseLabel;              // the matrix point without the replicate (groups replicates)
  int replicate = 0;                  // 0-based replicate number (run.replicates)
  // Flow regime measured from the run's own frames (regime_measure.h), and what it measured.
  std::string regime;
  double airborneFraction = 0;        // mean share of beads in free flight, steady frames
  double restFraction = 0;            // share of steady frames with the bed at rest in the drum
  double surfaceBend_deg = 0;         // mean bend of the free surface (flat = 0)
  double carriedFraction = 0;         // mean share of beads carried over the top by the wall
  double reposeAngle_deg = 0;         // steady-state mean dynamic angle of repose
  double reposeSpread_deg = 0;        // its standard deviation over the steady-state frames
  double weightedLaceyBulk = 0;       // final M (eq. 8), all beads: 0 = mixed
  double weightedLaceySurface = 0;    // final M, front layer
  // The same M averaged over the grid offsets of analysis.grid_offsets (mixing.h), and its
  // spread (max - min of the steady-state means over the offsets). The verdicts use the mean.
  double weightedLaceyBulkGridMean = 0, weightedLaceyBulkGridSpread = 0;
  double weightedLaceySurfaceGridMean = 0, weightedLaceySurfaceGridSpread = 0;
  double laceyBulk = 0;               // final classical Lacey index, all beads: 1 = random
  double laceySurface = 0;            // final classical Lacey index, front layer
  int petals = 0;                     // sun-pattern petals (petals.h)
  double radialSegregation = 0;       // coreSegregation (radial.h): > 0 core, < 0 reverse
  double activeLayerThickness_m = 0;  // from the normal-line velocity profile (fields.h)
  double steadyStateTime_s = 0;       // start of the steady state of M (series.h), NaN: none
  double steadyStateRevolutions = 0;  // the same in drum revolutions
  double runRevolutions = 0;          // length of the run (a missing steady state is "none
  double runTime_s = 0;               //   within runRevolutions / runTime_s")
};

std::string summaryCsvHeader();               // the column names, comma-separated, no newline
std::string summaryCsvRow(const RunSummary&);  // one row, same order, no newline
void writeSummaryCsv(std::ostream& out, std::span<const RunSummary> runs);  // header + rows

// One of the paper's findings, judged from our runs.
struct Finding {
  std::string claim;     // the paper's statement
  std::string verdict;   // "reproduced", "not reproduced" or "not tested" (runs missing)
  std::string evidence;  // the numbers and the rule used
};

// The paper's qualitative findings, each judged by a stated rule (see report.cpp):
//  1. rolling and cascading: M falls with increasing rpm (per volume ratio, Spearman rank
//     correlation of M with rpm <= -0.5 and M at the fastest speed below M at the slowest);
//  2. reverse segregation at 80 rpm, volume ratio 1 (radialSegregation < 0);
//  3. no reverse segregation at 56 rpm, volume ratio 1 (radialSegregation > 0);
//  4. cataracting: M falls with decreasing volume ratio (per rpm, M strictly increasing with
//     the volume ratio);
//  5. rolling and cascading: the volume ratio has little influence (per rpm, the range of M
//     over the volume ratios <= 25% of their mean);
//  6. the steady state takes longer in the cataracting regime (mean steady-state revolutions of
//     cataracting runs above that of rolling and cascading runs).
std::vector<Finding> paperFindings(std::span<const RunSummary> runs);

// Markdown: a table of our numbers beside the paper's where the paper gives one (repose angle
// and petals at 2 rpm, regime per speed), then the findings with their verdicts.
void writePaperComparison(std::ostream& out, std::span<const RunSummary> runs);

}  // namespace drumseg::analysis
