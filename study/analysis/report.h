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
  std::string run;                    // run label (matrix point and replicate)
  std::string runId;                  // its folder under runs/ (empty for a lone run.h5)
  double paperRpm = 0;                // the paper's speed the run stands for
  double rpm = 0;                     // the simulated drum's speed
  double volumeRatio = 0;             // small : big solid volume
  double smallVolumeFraction = 0;     // abar: the small beads' share of the bed's solid volume
  double froude = 0;                  // R omega^2 / g
  std::string caseLabel;              // the matrix point without the replicate (groups replicates)
  // Every matrix key of the study -> the run's value (RunSpec::matrixPoint): summary.csv's
  // matrix-key columns, and what the figures and verdicts group the cases by.
  std::vector<std::pair<std::string, std::string>> point;
  int replicate = 0;                  // 1 .. run.replicates (RunSpec::replicate)
  // Flow regime measured from the run's own frames (regime_measure.h), and what it measured.
  std::string regime;
  double airborneFraction = 0;        // mean share of beads a small diameter clear, steady frames
  // Free flight over the burst after the run (free_flight.h): ballistic beads, beads touching
  // nothing; NaN (and 0 frames) without a burst.
  double freeFlightFraction = 0, touchingNothingFraction = 0;
  double freeFlightThreshold = 0;     // cataracting above: the share one surface layer holds
  int burstFrames = 0;
  double burstInterval_s = 0;
  double restFraction = 0;            // share of steady frames with the bed at rest in the drum
  double surfaceBend_deg = 0;         // bend of the mean free surface: spread of the slopes of
                                      // its thirds (flat = 0)
  double carriedFraction = 0;         // mean share of beads carried over the top by the wall
  double reposeAngle_deg = 0;         // steady-state mean dynamic angle of repose
  double reposeSpread_deg = 0;        // its standard deviation over the steady-state frames
  double weightedLaceyBulk = 0;       // final M (eq. 8), all beads: 0 = mixed
  double weightedLaceySurface = 0;    // final M, front layer
  // The same M averaged over the grid offsets of analysis.grid_offsets (mixing.h), and its
  // spread (max - min of the steady-state means over the offsets). The verdicts use the mean.
  double weightedLaceyBulkGridMean = 0, weightedLaceyBulkGridSpread = 0;
  double weightedLaceySurfaceGridMean = 0, weightedLaceySurfaceGridSpread = 0;
  // Batch-means standard errors of the steady-state means of the grid-averaged bulk M and of the
  // radial core index over the run's frames (stats.h batchMeansSE): a one-bed run's own
  // uncertainty. NaN with fewer than 4 steady-state frames.
  double weightedLaceyBulkGridMeanSE = 0, radialSegregationSE = 0;
  double laceyBulk = 0;               // final classical Lacey index, all beads: 1 = random
  double laceySurface = 0;            // final classical Lacey index, front layer
  int petals = 0;                     // sun-pattern petals (petals.h)
  double radialSegregation = 0;       // coreSegregation (radial.h): > 0 core, < 0 reverse
  double activeLayerThickness_m = 0;  // from the normal-line velocity profile (fields.h)
  double activeLayerTemperature_m2ps2 = 0;  // its mean granular temperature (Fig. 12's quantity)
  double activeLayerShearRate_1ps = 0;      // its mean shear rate (Fig. 11's slope, fields.h)
  // Fig. 15's impinging area (impinging.h): its share of the bed's cells, its beads' density over
  // the median cell's, and the hottest cell's temperature over the active layer's. NaN: none.
  double impingingAreaFraction = 0, impingingRelativeDensity = 0, hottestTemperatureContrast = 0;
  double steadyStateOnset_s = 0;       // start of the steady state of the grid-averaged M
                                       // (series.h), NaN: none
  double steadyStateOnsetRevolutions = 0;  // the same in drum revolutions
  // The fill at t = 0 (the settled bed, before the drum turned) and the shuffled-label control of
  // the last frame (baseline_step.cpp, shuffle_control.h). NaN: not computed.
  double fillWeightedLaceyBulkGridMean = 0, fillWeightedLaceySurfaceGridMean = 0, fillRadialSegregation = 0;
  double shuffledBulkMMean = 0, shuffledBulkMSd = 0, shuffledRadialMean = 0, shuffledRadialSd = 0;
  // Largest and 99.9th-percentile overlap of any contact (bead-bead, bead-wall) over the frames
  // after the fill, relative to the smaller radius (overlaps.h). NaN: not measured.
  double maxOverlapFraction = 0, overlapP999Fraction = 0;
  double runRevolutions = 0;          // length of the run (a missing steady state is "none
  double runTime_s = 0;               //   within runRevolutions / runTime_s")
};

// The bulk M (grid mean) over its largest value for the bed's composition, sqrt(abar (1 - abar))
// (eq. 8 with every cell of one kind): comparable between volume ratios. NaN without abar.
double normalisedM(const RunSummary& r);

// summary.csv: the columns of summaryColumns() (columns.h), in that order, with a column per
// matrix key (of `point`, the first run's for the header) after `case`; no newline.
std::string summaryCsvHeader(const std::vector<std::pair<std::string, std::string>>& point = {});
std::string summaryCsvRow(const RunSummary&);
void writeSummaryCsv(std::ostream& out, std::span<const RunSummary> runs);  // header + rows

// One of the paper's findings, judged from our runs.
struct Finding {
  std::string claim;     // the paper's statement
  // "reproduced": the paper's effect is resolved (its interval excludes no effect);
  // "contradicted": the opposite effect is resolved; "not resolved": neither, and
  // "not resolved (1 bed)" when one run per case and the effect is inside that run's own
  // window error; "not tested": the runs it needs are missing.
  std::string verdict;
  std::string evidence;  // the numbers, their intervals and the rule used
};


// The paper's qualitative findings, each judged from the case means and their 95 % intervals
// (t over the replicates; with one replicate per case, "1 bed", normal intervals with each
// run's batch-means standard error of its window: never a sigma from another drum). M is the grid-averaged bulk index (weightedLaceyBulkGridMean). A case's regime is the
// measured regime most of its replicates show. Runs are pooled per group, never averaged first.
//  1. rolling and cascading: M falls with increasing rpm (per volume ratio with >= 3 such
//     speeds: least-squares slope of M on ln(rpm) < 0);
//  2. reverse segregation at 80 rpm, volume ratio 1 (mean radial core index < 0);
//  3. no reverse segregation at 56 rpm, volume ratio 1 (mean radial core index > 0);
//  4. cataracting: M falls with decreasing volume ratio (per cataracting rpm with >= 2 ratios:
//     slope of M on the volume ratio > 0);
//  5. rolling and cascading: the volume ratio has little influence (equivalence, per rpm: the
//     90 % interval of M(largest ratio) - M(smallest) inside +/- 25 % of the rpm's mean M;
//     contradicted when it lies wholly outside);
//  6. the steady state takes longer in the cataracting regime (steady-state revolutions of the
//     cataracting runs minus those of the rolling/cascading runs > 0; a run without a steady
//     state is listed, and any makes the finding at best "not resolved");
//  7. rolling and cascading: the active layer's granular temperature rises with rpm (Figs.
//     11-12; per volume ratio with >= 3 such speeds: slope of ln T on ln(rpm) > 0);
//  8. cataracting (56 and 80 rpm): M does not fall with speed (M(80) - M(56) > 0 per ratio);
//  9. rolling and cascading: the shear rate of the flowing layer is about constant (Fig. 11;
//     per volume ratio, the 90 % interval of d ln(shear rate) / d ln(rpm) inside +/- 0.5);
// 10. rolling and cascading: the time to the steady state does not depend on rpm (per volume
//     ratio, the 90 % interval of (d onset / d ln rpm) / mean onset inside +/- 0.5).
// 11. cataracting: an impinging area at 80 rpm and none at 56 (Fig. 15, ratio 1; impinging.h).
// "About constant" sits between the paper's exponent 0 and the alternative exponent 1 (a rate in
// proportion to the speed; a fixed time in seconds): the margin 0.5 is their midpoint.
// Several groups (ratios, speeds): reproduced when every group is, contradicted when any is.
std::vector<Finding> paperFindings(std::span<const RunSummary> runs);

// Markdown: our numbers (case mean and 95 % interval) beside the paper's where the paper gives
// one (repose angle and petals at 2 rpm, the regime per speed, the 80 rpm radial index), then
// the findings with their verdicts.
void writePaperComparison(std::ostream& out, std::span<const RunSummary> runs);

}  // namespace drumseg::analysis
