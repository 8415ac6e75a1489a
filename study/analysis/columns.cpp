#include "study/analysis/columns.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "study/analysis/csv.h"
#include "study/analysis/regime.h"

namespace drumseg::analysis {
namespace {

using R = const RunSummary&;

// An undefined number is an empty cell (never 0).
std::string number(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

SummaryColumn label(ColumnDoc doc, std::function<std::string(R)> text) {
  return {std::move(doc), [text](R r) { return csvText(text(r)); }, {}, false};
}

SummaryColumn measure(ColumnDoc doc, double (*value)(R), bool bootstrap = false) {
  return {std::move(doc), [value](R r) { return number(value(r)); }, value, bootstrap};
}

// A number of the run's set-up, written but not averaged (it is the case's own label).
SummaryColumn setting(ColumnDoc doc, double (*value)(R)) {
  return {std::move(doc), [value](R r) { return number(value(r)); }, {}, false};
}

const char* kGridMean =
    " Averaged over the grid and its half-cell shifts (analysis.grid_offsets): the index the "
    "verdicts and charts use.";

}  // namespace

const std::vector<SummaryColumn>& summaryColumns() {
  static const std::vector<SummaryColumn> c = {
      label({"run_label", "", "The run's matrix point and replicate as the plan prints it (e.g. `paper_rpm=4 "
                               "volume_ratio=1 replicate=2`); its folder is `run_id`."},
            [](R r) { return r.run; }),
      label({"run_id", "", "The run's folder under runs/: its matrix point and a hash of its physics keys."},
            [](R r) { return r.runId; }),
      label({"case", "", "The matrix point without the replicate: the runs that cases.csv averages."},
            [](R r) { return r.caseLabel; }),
      {{"replicate", "", "Replicate number, 1 to run.replicates; each replicate fills its own bed (replicate 1 "
                        "from fill.seed)."},
       [](R r) { return std::to_string(r.replicate); }, {}, false},
      setting({"paper_rpm", "rpm", "The paper's drum speed this run stands for (the study's drum.paper_rpm); "
                                   "the key the figures and verdicts group by."},
              [](R r) { return r.paperRpm; }),
      setting({"rpm", "rpm", "The speed the simulated drum turned at: paper_rpm x sqrt(R_paper / R) in a "
                             "Froude-scaled drum, else paper_rpm."},
              [](R r) { return r.rpm; }),
      setting({"volume_ratio", "1", "Small : big solid volume of the fill (fill.volume_ratio)."},
              [](R r) { return r.volumeRatio; }),
      setting({"small_volume_fraction", "1", "abar: the small beads' share of the bed's solid volume, as "
                                             "filled (ratio / (1 + ratio) for an exact fill)."},
              [](R r) { return r.smallVolumeFraction; }),
      setting({"froude", "1", "Froude number R omega^2 / g of the simulated drum."}, [](R r) { return r.froude; }),
      label({"regime", "", "Flow regime measured from the steady-state frames (slumping, rolling, cascading, "
                           "cataracting, centrifuging; study/analysis/regime_measure.h), from the four numbers "
                           "that follow."},
            [](R r) { return r.regime; }),
      label({"froude_band_regime", "", "The regimes whose Froude band holds this run's Froude number (Mellmann "
                                       "2001, Table 1: slumping 1e-5 to 1e-3, rolling 1e-4 to 1e-2, cascading "
                                       "1e-3 to 0.1, cataracting 0.1 to 1, centrifuging from 1): a comparison, "
                                       "not the measured regime."},
            [](R r) { return froudeBandRegimes(r.froude); }),
      measure({"free_flight_fraction", "1", "Mean share of beads in ballistic flight over the burst after the "
                                            "last frame: touching no bead or wall at both ends of an interval, "
                                            "their velocity changed by g within a tenth of g "
                                            "(study/analysis/free_flight.h); above free_flight_threshold: cataracting. Empty "
                                            "without a burst (run.burst_frames 0)."},
              [](R r) { return r.freeFlightFraction; }),
      measure({"free_flight_threshold", "1", "Cataracting above this free_flight_fraction: the share of the "
                                             "beads one layer on the free surface holds (chord x L / d^2 over "
                                             "the beads; more flying beads than that are a curtain, not the "
                                             "top layer's hops; free_flight.h)."},
              [](R r) { return r.freeFlightThreshold; }),
      measure({"touching_nothing_fraction", "1", "Mean share of beads touching no bead or wall in a burst "
                                                 "frame (no force but gravity at that instant)."},
              [](R r) { return r.touchingNothingFraction; }),
      measure({"airborne_fraction", "1", "Mean share of beads one small diameter clear of every bead and the "
                                         "cylinder over the steady-state frames (the gap rule); decides "
                                         "cataracting above 0.01 only for a run without a burst."},
              [](R r) { return r.airborneFraction; }),
      measure({"rest_fraction", "1", "Share of steady-state frames with the bed at rest in the drum; above 0.2: "
                                     "slumping."},
              [](R r) { return r.restFraction; }),
      measure({"surface_bend_deg", "deg", "Bend of the mean free surface: the largest minus the smallest slope of "
                                          "its lower, middle and upper third (0 = flat); above 5 deg by 1.96 x "
                                          "its noise: cascading, below it by as much: rolling, else "
                                          "'rolling or cascading'."},
              [](R r) { return r.surfaceBend_deg; }),
      measure({"carried_fraction", "1", "Mean share of beads the wall carries over the top (the quadrant past "
                                        "it, moving with the drum); above 0.125: centrifuging."},
              [](R r) { return r.carriedFraction; }),
      measure({"repose_angle_deg", "deg", "Dynamic angle of repose: the mean over the steady-state frames of the "
                                          "free surface's fitted slope (study/analysis/repose.h)."},
              [](R r) { return r.reposeAngle_deg; }),
      measure({"repose_spread_deg", "deg", "Standard deviation of that angle over the steady-state frames."},
              [](R r) { return r.reposeSpread_deg; }),
      measure({"weighted_lacey_bulk", "1", "Weighted Lacey index M (the paper's eq. 8; 0 = mixed) of all beads, "
                                           "steady-state mean on the paper's grid alone."},
              [](R r) { return r.weightedLaceyBulk; }),
      measure({"weighted_lacey_surface", "1", "The same for the front layer (the beads a camera sees through the "
                                              "front plate), paper's grid alone."},
              [](R r) { return r.weightedLaceySurface; }),
      measure({"weighted_lacey_bulk_grid_mean", "1", std::string("M of all beads, steady-state mean.") + kGridMean},
              [](R r) { return r.weightedLaceyBulkGridMean; }),
      measure({"weighted_lacey_bulk_grid_mean_se", "1", "Batch-means standard error of that steady-state mean over "
                                                        "the run's frames (batches of ceil(sqrt(n)) frames): the "
                                                        "run's own uncertainty, what a one-bed study is judged with."},
              [](R r) { return r.weightedLaceyBulkGridMeanSE; }),
      measure({"weighted_lacey_bulk_normalised", "1", "weighted_lacey_bulk_grid_mean / sqrt(abar (1 - abar)): M of "
                                                      "a fully segregated bed (every cell one kind) is sqrt(abar "
                                                      "(1 - abar)), so this compares beds of different composition."},
              [](R r) { return normalisedM(r); }),
      measure({"weighted_lacey_bulk_grid_spread", "1", "Largest minus smallest of that M over the grid offsets: "
                                                       "how much the grid's placement moves it."},
              [](R r) { return r.weightedLaceyBulkGridSpread; }),
      measure({"weighted_lacey_surface_grid_mean", "1", std::string("M of the front layer.") + kGridMean},
              [](R r) { return r.weightedLaceySurfaceGridMean; }),
      measure({"weighted_lacey_surface_grid_spread", "1", "Its spread over the grid offsets."},
              [](R r) { return r.weightedLaceySurfaceGridSpread; }),
      measure({"fill_weighted_lacey_bulk_grid_mean", "1", "The same M of all beads in the settled bed at t = 0, before "
                                                          "the drum turned: the fill's own offset, not a random mix."},
              [](R r) { return r.fillWeightedLaceyBulkGridMean; }),
      measure({"change_weighted_lacey_bulk_grid_mean", "1", "weighted_lacey_bulk_grid_mean minus its fill value: what "
                                                            "the turning drum did."},
              [](R r) { return r.weightedLaceyBulkGridMean - r.fillWeightedLaceyBulkGridMean; }),
      measure({"shuffled_weighted_lacey_bulk_mean", "1", "M of the last frame with the species dealt again at random "
                                                         "over the same positions (20 deals): the random-mix floor."},
              [](R r) { return r.shuffledBulkMMean; }),
      measure({"shuffled_weighted_lacey_bulk_sd", "1", "Standard deviation of that floor over the 20 deals."},
              [](R r) { return r.shuffledBulkMSd; }),
      measure({"fill_weighted_lacey_surface_grid_mean", "1", "M of the front layer at t = 0."},
              [](R r) { return r.fillWeightedLaceySurfaceGridMean; }),
      measure({"change_weighted_lacey_surface_grid_mean", "1", "weighted_lacey_surface_grid_mean minus its fill value."},
              [](R r) { return r.weightedLaceySurfaceGridMean - r.fillWeightedLaceySurfaceGridMean; }),
      measure({"lacey_bulk", "1", "Classical Lacey index of all beads (0 = segregated, 1 = random), steady-state "
                                  "mean."},
              [](R r) { return r.laceyBulk; }),
      measure({"lacey_surface", "1", "The same for the front layer."}, [](R r) { return r.laceySurface; }),
      measure({"petals", "", "Petals of the sun pattern: peaks of the big-bead fraction around an annulus near the wall, "
                             "steady-state frames pooled in the drum's frame (study/analysis/petals.h)."},
              [](R r) { return static_cast<double>(r.petals); }, true),
      measure({"radial_segregation", "1", "Radial core index: +1 a pure small-bead core, -1 small beads all at "
                                          "the wall (reverse), ~0 random (study/analysis/radial.h)."},
              [](R r) { return r.radialSegregation; }),
      measure({"radial_segregation_se", "1", "Batch-means standard error of the steady-state radial core index."},
              [](R r) { return r.radialSegregationSE; }),
      measure({"fill_radial_segregation", "1", "The radial core index of the settled bed at t = 0, before any flow "
                                               "(the reduced study's beds read -0.05 to -0.12, where a random deal of a "
                                               "frame's positions reads 0.00 +/- 0.05)."},
              [](R r) { return r.fillRadialSegregation; }),
      measure({"change_radial_segregation", "1", "radial_segregation minus its fill value."},
              [](R r) { return r.radialSegregation - r.fillRadialSegregation; }),
      measure({"shuffled_radial_segregation_mean", "1", "The radial core index of the last frame with the species "
                                                        "dealt again at random (20 deals): the random-mix floor."},
              [](R r) { return r.shuffledRadialMean; }),
      measure({"shuffled_radial_segregation_sd", "1", "Standard deviation of that floor over the 20 deals."},
              [](R r) { return r.shuffledRadialSd; }),
      measure({"active_layer_thickness_m", "m", "Depth of the flowing layer: from the free surface to the first zero "
                                                "of the along-surface velocity below it, on the line normal to the "
                                                "surface through the drum centre (study/analysis/fields.h)."},
              [](R r) { return r.activeLayerThickness_m; }),
      measure({"active_layer_temperature_m2ps2", "m^2/s^2", "Sample-weighted mean granular temperature of the "
                                                            "active layer on that normal line (the paper's Fig. 12 "
                                                            "quantity)."},
              [](R r) { return r.activeLayerTemperature_m2ps2; }),
      measure({"active_layer_shear_rate_1ps", "1/s", "Mean shear rate of the active layer on that normal line: "
                                                      "-u / (s - s0) from the layer's base s0 (u = 0) to the "
                                                      "centre of its top bin (the slope of the paper's Fig. 11 "
                                                      "profiles; study/analysis/fields.h)."},
              [](R r) { return r.activeLayerShearRate_1ps; }),
      measure({"impinging_area_fraction", "1", "Share of the bed's grid cells that are an impinging area (Fig. 15): "
                                               "hotter than the active layer's mean temperature and with more "
                                               "fluctuating than mean kinetic energy, 3 T > |<v>|^2 "
                                               "(study/analysis/impinging.h)."},
              [](R r) { return r.impingingAreaFraction; }),
      measure({"impinging_relative_density", "1", "Beads per impinging cell over the median occupied cell "
                                                  "(< 1: the low concentration of Fig. 15); empty: no such cell."},
              [](R r) { return r.impingingRelativeDensity; }),
      measure({"hottest_temperature_contrast", "1", "The hottest cell's granular temperature over the active "
                                                    "layer's mean."},
              [](R r) { return r.hottestTemperatureContrast; }),
      measure({"steady_state_onset_s", "s", "When the steady state of the grid-averaged bulk M began, in "
                                            "simulated seconds since the drum started; empty: none reached. "
                                            "Not the averaging window (the study key "
                                            "analysis.steady_state_revolutions)."},
              [](R r) { return r.steadyStateOnset_s; }),
      measure({"steady_state_onset_revolutions", "rev", "The same onset in drum revolutions."},
              [](R r) { return r.steadyStateOnsetRevolutions; }),
      measure({"max_overlap_fraction", "1", "The deepest overlap of any contact (bead-bead or bead-wall) in the "
                                            "frames after the fill, relative to the smaller radius; above 0.1 the "
                                            "run is flagged in paper_comparison.md (study/analysis/overlaps.h)."},
              [](R r) { return r.maxOverlapFraction; }),
      measure({"overlap_p999_fraction", "1", "The 99.9th percentile of those overlaps (bins of 1e-4)."},
              [](R r) { return r.overlapP999Fraction; }),
      setting({"run_revolutions", "rev", "Length of the run in revolutions."}, [](R r) { return r.runRevolutions; }),
      setting({"run_time_s", "s", "Length of the run in simulated seconds."}, [](R r) { return r.runTime_s; }),
      setting({"burst_frames", "", "Frames of the burst after the last frame (run.burst_frames; 0: none)."},
              [](R r) { return static_cast<double>(r.burstFrames); }),
      setting({"burst_interval_s", "s", "Time between burst frames (run.burst_interval_s, whole steps)."},
              [](R r) { return r.burstInterval_s; }),
  };
  return c;
}

const std::vector<ColumnDoc>& casesColumns() {
  static const std::vector<ColumnDoc> c = {
      {"case", "", "The matrix point (summary.csv's `case`)."},
      {"paper_rpm", "rpm", "The paper's drum speed of the case."},
      {"volume_ratio", "1", "Small : big solid volume of the fill."},
      {"froude", "1", "Froude number of the simulated drum."},
      {"regime", "", "The measured regime most of the case's runs show."},
      {"regime_runs", "", "How many of the case's runs show that regime (of `runs`)."},
      {"runs", "", "Runs (replicates) of the case."},
      {"quantity", "", "Which summary.csv number this row is about (every column of summary.csv that has a "
                       "unit or is a count, from `free_flight_fraction` on)."},
      {"mean", "as quantity", "Mean over the runs that computed it (undefined values left out)."},
      {"sd", "as quantity", "Sample standard deviation over those runs."},
      {"n", "", "How many runs computed it."},
      {"ci_low", "as quantity", "Lower end of the 95 % interval of the mean (empty with n = 1)."},
      {"ci_high", "as quantity", "Upper end of that interval."},
      {"interval", "", "`t95`: Student t interval of the mean; `bootstrap95`: percentile bootstrap (the petal "
                       "count)."},
  };
  return c;
}

const std::vector<ColumnDoc>& runsColumns() {
  static const std::vector<ColumnDoc> c = {
      {"run_id", "", "The run's folder under runs/."},
      {"bed_id", "", "The settled bed it starts from, under beds/."},
      {"run_label", "", "Its matrix point and replicate, as in summary.csv."},
      {"rpm", "rpm", "The speed the simulated drum turns at."},
      {"paper_rpm", "rpm", "The paper's speed it stands for."},
      {"volume_ratio", "1", "Small : big solid volume."},
      {"froude", "1", "Froude number of the simulated drum."},
      {"particles", "", "Beads in the run."},
      {"frames", "", "Frames it writes to run.h5."},
      {"steps", "", "Time steps it integrates."},
      {"dt_s", "s", "Its time step: integration.dt_s, or the one `integration.dt_s: auto` gave "
                    "(integration.dt_collision_fraction x its shortest collision period)."},
  };
  return c;
}

const std::vector<ColumnDoc>& laceyColumns() {
  static const std::vector<ColumnDoc> c = {
      {"revolutions", "rev", "Drum revolutions since the drum started."},
      {"time_s", "s", "Simulated time since the drum started."},
      {"weighted_lacey_bulk", "1", "M of all beads in this frame, paper's grid."},
      {"weighted_lacey_surface", "1", "M of the front layer, paper's grid."},
      {"lacey_bulk", "1", "Classical Lacey index of all beads (1 = random)."},
      {"lacey_surface", "1", "Classical Lacey index of the front layer."},
      {"surface_particles", "", "Beads in the front layer."},
      {"repose_angle_deg", "deg", "Dynamic angle of repose of this frame."},
      {"core_segregation", "1", "Radial core index of this frame (+1 small core, -1 reverse)."},
      {"weighted_bulk_grid_mean", "1", "M of all beads averaged over the grid offsets."},
      {"weighted_bulk_grid_spread", "1", "Its largest minus smallest over the offsets."},
      {"weighted_surface_grid_mean", "1", "M of the front layer averaged over the grid offsets."},
      {"weighted_surface_grid_spread", "1", "Its spread over the offsets."},
  };
  return c;
}

std::string matrixKeyHeader(const std::vector<std::pair<std::string, std::string>>& point) {
  std::string h;
  for (const auto& [key, value] : point) h.append(",").append(csvText(key));  // (append: GCC 12 bug 105329)
  return h;
}

std::string matrixKeyCells(const std::vector<std::pair<std::string, std::string>>& point) {
  std::string cells;
  for (const auto& [key, value] : point) {
    char* end = nullptr;
    std::strtod(value.c_str(), &end);
    const bool isNumber = !value.empty() && *end == '\0';
    cells.append(",").append(isNumber ? value : csvText(value));  // a number as it is, as every number column
  }
  return cells;
}

std::string csvHeader(const std::vector<ColumnDoc>& columns) {
  std::string h;
  for (const ColumnDoc& c : columns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

namespace {

void table(std::ostringstream& out, const std::string& title, const std::string& intro,
           const std::vector<ColumnDoc>& columns) {
  out << "\n## " << title << "\n\n" << intro << "\n\n| column | unit | meaning |\n|---|---|---|\n";
  for (const ColumnDoc& c : columns)
    out << "| `" << c.name << "` | " << (c.unit.empty() ? "-" : c.unit) << " | " << c.meaning << " |\n";
}

std::vector<ColumnDoc> docs(const std::vector<SummaryColumn>& columns) {
  std::vector<ColumnDoc> d;
  for (const SummaryColumn& c : columns) d.push_back(c.doc);
  return d;
}

}  // namespace

std::string columnDictionaryMarkdown() {
  std::ostringstream out;
  out << "# The columns of a study's tables\n\n"
         "Generated by `drumseg keys --columns` from study/analysis/columns.cpp, the list the tables "
         "themselves are written from. Units: `1` a dimensionless number, `-` a label or a count. An "
         "empty cell is a number that could not be computed (never 0). Text cells are quoted as RFC "
         "4180 does.\n";
  const std::string perKey =
      " Besides these, one column per matrix key of the study, named by the key (e.g. "
      "`material.friction_particle`, or `drum.paper_rpm` and `fill.volume_ratio` in a speed x ratio "
      "study), with the value the run's matrix point gives it (a key a `cases` entry leaves out: its "
      "base value; `integration.dt_s: auto`: the step it gave), placed right after `";
  table(out, "summary.csv",
        "One row per run, written by `drumseg figures` into the study's folder." + perKey + kMatrixKeysAfter + "`.",
        docs(summaryColumns()));
  table(out, "cases.csv",
        "One row per case and quantity: the replicates of a case summarised. Every number column of "
        "summary.csv from `free_flight_fraction` to `overlap_p999_fraction` is a quantity." + perKey +
            kMatrixKeysAfter + "`.",
        casesColumns());
  table(out, "runs.csv",
        "One row per run, written by `drumseg plan` before anything runs." + perKey + kRunsMatrixKeysAfter + "`.",
        runsColumns());
  table(out, "runs/<id>/lacey.csv", "One row per frame of a run, written by `drumseg analyze`.", laceyColumns());
  return out.str();
}

}  // namespace drumseg::analysis
