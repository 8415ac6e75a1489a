#include "study/analysis/report.h"

#include "study/analysis/cases.h"
#include "study/analysis/columns.h"
#include "study/analysis/csv.h"
#include "study/analysis/overlaps.h"
#include "study/analysis/regime.h"
#include "study/analysis/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace drumseg::analysis {
namespace {

constexpr double kNaNReport = std::numeric_limits<double>::quiet_NaN();

// In the report an index that could not be computed reads "undefined"; in the CSV it is empty.
std::string fmt(double v, const char* f = "%.6g") {
  if (std::isnan(v)) return "undefined";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

}  // namespace

double normalisedM(const RunSummary& r) {
  const double a = r.smallVolumeFraction;
  return a > 0 && a < 1 ? r.weightedLaceyBulkGridMean / std::sqrt(a * (1 - a)) : std::nan("");
}

std::string summaryCsvHeader(const std::vector<std::pair<std::string, std::string>>& point) {
  std::string h;
  for (const SummaryColumn& c : summaryColumns()) {
    h.append(h.empty() ? "" : ",").append(c.doc.name);
    if (c.doc.name == kMatrixKeysAfter) h += matrixKeyHeader(point);
  }
  return h;
}

std::string summaryCsvRow(const RunSummary& r) {
  std::string row;
  for (const SummaryColumn& c : summaryColumns()) {
    if (&c != &summaryColumns().front()) row += ',';
    row += c.cell(r);
    if (c.doc.name == kMatrixKeysAfter) row += matrixKeyCells(r.point);
  }
  return row;
}

void writeSummaryCsv(std::ostream& out, std::span<const RunSummary> runs) {
  out << summaryCsvHeader(runs.empty() ? std::vector<std::pair<std::string, std::string>>{} : runs.front().point)
      << '\n';
  for (const auto& r : runs) out << summaryCsvRow(r) << '\n';
}

namespace {

enum class Outcome { Reproduced, Contradicted, NotResolved };

// sign +1: the paper's effect makes the quantity positive; -1: negative.
Outcome judge(const Interval& i, int sign) {
  if (!std::isfinite(i.low) || !std::isfinite(i.high)) return Outcome::NotResolved;
  if (sign > 0 ? i.low > 0 : i.high < 0) return Outcome::Reproduced;
  if (sign > 0 ? i.high < 0 : i.low > 0) return Outcome::Contradicted;
  return Outcome::NotResolved;
}

// "Contradicted when any group is" over m groups asks whether at least one of m tests rejects:
// Holm's procedure rejects one iff the smallest p-value is below 0.05 / m, so a group's
// contradiction must be resolved by its interval at level 1 - 0.05 / m. ("Reproduced when every
// group is" is an intersection-union test: each at 0.05, no correction.)
double holmLevel(std::size_t groups, double alpha = 0.05) { return 1 - alpha / static_cast<double>(std::max<std::size_t>(groups, 1)); }

std::string holmNote(std::size_t groups, double alpha = 0.05) {
  if (groups < 2) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, "; a contradiction must hold at the Holm level of %zu groups (%.4g %% intervals)",
                groups, 100 * holmLevel(groups, alpha));
  return buf;
}

// Every group must show the effect; one resolved the other way contradicts the finding.
Outcome combine(const std::vector<Outcome>& groups) {
  if (std::find(groups.begin(), groups.end(), Outcome::Contradicted) != groups.end())
    return Outcome::Contradicted;
  const bool all = !groups.empty() && std::all_of(groups.begin(), groups.end(), [](Outcome o) {
    return o == Outcome::Reproduced;
  });
  return all ? Outcome::Reproduced : Outcome::NotResolved;
}

std::string outcomeText(Outcome o) {
  return o == Outcome::Reproduced ? "reproduced" : o == Outcome::Contradicted ? "contradicted" : "not resolved";
}

std::string withInterval(const Interval& i, const char* f = "%.3f") {
  std::string t = fmt(i.value, f);
  if (std::isfinite(i.low) && std::isfinite(i.high)) {
    t += " [";
    t += fmt(i.low, f);
    t += ", ";
    t += fmt(i.high, f);
    t += "]";
  }
  return t;
}

bool flowing(const std::string& regime) {
  return regime == "rolling" || regime == "cascading" || regime == "rolling or cascading";
}
bool cataracting(const std::string& regime) { return regime == "cataracting"; }

double mOf(const RunSummary& r) { return r.weightedLaceyBulkGridMean; }

// The measured regimes of every run at one speed: "rolling in 6 of 9 runs, cascading in 3 of 9".
std::string regimeVotes(const std::vector<CaseSummary>& cases, double rpm, std::string& majority, double& froude) {
  std::map<std::string, int> votes;
  int n = 0;
  for (const auto& c : cases)
    if (same(c.paperRpm, rpm))
      for (const RunSummary* r : c.runs) ++votes[r->regime], ++n, froude = c.froude;
  std::vector<std::pair<int, std::string>> order;
  for (const auto& [name, k] : votes) order.emplace_back(-k, name);
  std::sort(order.begin(), order.end());
  std::string t;
  for (const auto& [k, name] : order) t += (t.empty() ? "" : ", ") + name + " in " + std::to_string(-k) + " of " + std::to_string(n) + (n == 1 ? " run" : " runs");
  majority = order.empty() ? "" : order.front().second;
  return t;
}


// Why a regime group is empty: what each speed measured.
std::string measuredRegimes(const std::vector<CaseSummary>& cases) {
  std::vector<double> rpms;
  for (const auto& c : cases)
    if (std::none_of(rpms.begin(), rpms.end(), [&](double r) { return same(r, c.paperRpm); })) rpms.push_back(c.paperRpm);
  std::sort(rpms.begin(), rpms.end());
  std::string t;
  for (double rpm : rpms) {
    std::string majority;
    double froude = 0;
    t += (t.empty() ? "" : "; ") + fmt(rpm) + " rpm " + regimeVotes(cases, rpm, majority, froude);
  }
  return "measured regimes: " + t;
}

// The interval with its bounds undefined: a one-bed value without an error of its own.
Interval withoutBounds(Interval i) {
  i.low = i.high = kNaNReport;
  return i;
}

bool knownSigma(double sigma) { return sigma > 0 && std::isfinite(sigma); }

// The error of one run's value when a study has one bed per case: the root mean square of the
// runs' own batch-means standard errors (NaN when any is missing: no interval, never a sigma
// borrowed from another drum).
double rmsError(const std::vector<double>& se) {
  if (se.empty()) return kNaNReport;
  double ss = 0;
  for (double e : se) ss += e * e;
  return std::sqrt(ss / static_cast<double>(se.size()));
}

// How the findings are judged: from the replicates' own spread, or, with one run per case
// ("1 bed"), with each run's batch-means standard error of its window as its known sigma.
struct Judge {
  std::vector<CaseSummary> cases;
  bool single = false;

  Interval mean(const std::vector<double>& v, double sigma) const {
    if (!single) return meanInterval(v);
    return knownSigma(sigma) ? meanIntervalKnownSigma(v, sigma) : withoutBounds(meanInterval(v));
  }
  Interval difference(const std::vector<double>& a, const std::vector<double>& b, double sigma,
                      double level = 0.95) const {
    if (!single) return differenceInterval(a, b, level);
    return knownSigma(sigma) ? differenceIntervalKnownSigma(a, b, sigma, level)
                             : withoutBounds(differenceInterval(a, b, level));
  }
  Interval slope(const std::vector<double>& x, const std::vector<double>& y, double sigma,
                 double level = 0.95) const {
    if (!single) return slopeInterval(x, y, level);
    return knownSigma(sigma) ? slopeIntervalKnownSigma(x, y, sigma, level) : withoutBounds(slopeInterval(x, y, level));
  }
  Finding finding(std::string claim, bool tested, Outcome o, std::string evidence) const {
    std::string verdict = !tested ? "not tested" : outcomeText(o);
    if (tested && single && o == Outcome::NotResolved) verdict += " (1 bed)";
    if (tested) evidence += single ? "; 1 bed per case: 95 % normal intervals with each run's batch-means standard "
                                     "error of its steady-state window (its frames, not bed-to-bed variation)"
                                   : "; 95 % t intervals over the replicates";
    return {std::move(claim), std::move(verdict), std::move(evidence)};
  }
  const CaseSummary* find(double rpm, double ratio) const {
    for (const auto& c : cases)
      if (same(c.paperRpm, rpm) && same(c.volumeRatio, ratio)) return &c;
    return nullptr;
  }
  // The cases in a regime group, by volume ratio (by rpm when byRpm; keys rounded against float
  // noise), each group sorted along the other key; groups of fewer than minCases left out.
  std::vector<std::vector<const CaseSummary*>> groupsIn(bool byRpm, bool (*inGroup)(const std::string&),
                                                      std::size_t minCases) const {
    std::map<long long, std::vector<const CaseSummary*>> byKey;
    for (const auto& c : cases)
      if (inGroup(c.regime)) byKey[std::llround((byRpm ? c.paperRpm : c.volumeRatio) * 1e6)].push_back(&c);
    std::vector<std::vector<const CaseSummary*>> out;
    for (auto& [key, g] : byKey) {
      if (g.size() < minCases) continue;
      std::sort(g.begin(), g.end(), [byRpm](auto a, auto b) {
        return byRpm ? a->volumeRatio < b->volumeRatio : a->paperRpm < b->paperRpm;
      });
      out.push_back(g);
    }
    return out;
  }
};

double largestGridSpread(const std::vector<const CaseSummary*>& cases) {
  double s = 0;
  for (auto* c : cases)
    for (const RunSummary* r : c->runs)
      if (std::isfinite(r->weightedLaceyBulkGridSpread)) s = std::max(s, r->weightedLaceyBulkGridSpread);
  return s;
}

std::string gridNote(const std::vector<const CaseSummary*>& cases) {
  return "largest spread of M over the grid offsets in these runs " + fmt(largestGridSpread(cases), "%.3f");
}

Finding findingSpeedTrend(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::vector<const CaseSummary*> used;
  std::string ev;
  const auto groups = j.groupsIn(false, flowing, 3);
  for (const auto& g : groups) {
    std::vector<double> x, y, se;
    for (auto* c : g)
      for (const RunSummary* r : c->runs) {
        x.push_back(std::log(c->paperRpm));
        y.push_back(mOf(*r));
        se.push_back(r->weightedLaceyBulkGridMeanSE);
      }
    const Interval s = j.slope(x, y, rmsError(se));
    const Interval family = j.slope(x, y, rmsError(se), holmLevel(groups.size()));
    outcomes.push_back(judge(s, -1) == Outcome::Reproduced ? Outcome::Reproduced
                       : judge(family, -1) == Outcome::Contradicted ? Outcome::Contradicted
                                                                    : Outcome::NotResolved);
    used.insert(used.end(), g.begin(), g.end());
    ev += "volume ratio " + fmt(g.front()->volumeRatio, "%.3g") + ": dM/d ln(rpm) = " + withInterval(s, "%.4f") +
          " over " + std::to_string(x.size()) + " runs at " + fmt(g.front()->paperRpm) + "-" + fmt(g.back()->paperRpm) +
          " rpm (M " + withInterval(g.front()->operator[]("weighted_lacey_bulk_grid_mean")) + " to " +
          withInterval(g.back()->operator[]("weighted_lacey_bulk_grid_mean")) + "); ";
  }
  if (outcomes.empty()) ev += "no volume ratio has 3 rolling/cascading speeds; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: slope < 0 resolved at every volume ratio with >= 3 rolling/cascading speeds" + holmNote(groups.size());
  if (!used.empty()) ev += "; " + gridNote(used);
  return j.finding("Rolling and cascading regimes: the degree of segregation decreases with increasing rotational speed.",
                   !outcomes.empty(), combine(outcomes), ev);
}

// ln(rpm) and ln(value) over a group's runs whose value is positive: a power law's exponent is
// the slope of one on the other.
void logLogPoints(const std::vector<const CaseSummary*>& g, double RunSummary::*value, std::vector<double>& x,
                  std::vector<double>& y) {
  for (auto* c : g)
    for (const RunSummary* r : c->runs)
      if (r->*value > 0) {
        x.push_back(std::log(c->paperRpm));
        y.push_back(std::log(r->*value));
      }
}

// Figs. 11-12: in the rolling and cascading regimes the active layer's granular temperature
// rises with the speed. The slope of ln T on ln(rpm) per volume ratio, as the speed trend of M.
Finding findingTemperatureTrend(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::string ev;
  const auto groups = j.groupsIn(false, flowing, 3);
  for (const auto& g : groups) {
    std::vector<double> x, y;
    logLogPoints(g, &RunSummary::activeLayerTemperature_m2ps2, x, y);
    // A run's mean temperature has no window error of its own: one bed leaves it unresolved.
    const Interval s = j.slope(x, y, kNaNReport);
    const Interval family = j.slope(x, y, kNaNReport, holmLevel(groups.size()));
    outcomes.push_back(judge(s, +1) == Outcome::Reproduced ? Outcome::Reproduced
                       : judge(family, +1) == Outcome::Contradicted ? Outcome::Contradicted
                                                                    : Outcome::NotResolved);
    ev += "volume ratio " + fmt(g.front()->volumeRatio, "%.3g") + ": d ln T / d ln(rpm) = " + withInterval(s, "%.3f") +
          " over " + std::to_string(x.size()) + " runs at " + fmt(g.front()->paperRpm) + "-" + fmt(g.back()->paperRpm) +
          " rpm (T " + fmt(g.front()->operator[]("active_layer_temperature_m2ps2").value, "%.3g") + " to " +
          fmt(g.back()->operator[]("active_layer_temperature_m2ps2").value, "%.3g") + " m^2/s^2); ";
  }
  if (outcomes.empty()) ev += "no volume ratio has 3 rolling/cascading speeds; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: slope > 0 resolved at every volume ratio with >= 3 rolling/cascading speeds" + holmNote(groups.size());
  return j.finding("Rolling and cascading regimes: the granular temperature of the active layer rises with the "
                   "rotational speed (Figs. 11-12).",
                   !outcomes.empty(), combine(outcomes), ev);
}

// The radial sign findings are judged on what the drum did, against what a random mix reads:
// the change of the core index from the fill (t = 0: the reduced study's settled beds already
// read -0.05 to -0.12) and the final index minus the shuffled-label control of the same frame. Reproduced: both resolved on the paper's side; contradicted: the change resolved
// the other way; else not resolved.
Finding findingRadialSign(const Judge& j, double rpm, int sign, const std::string& claim) {
  const CaseSummary* c = j.find(rpm, 1);
  const bool tested = c && c->operator[]("radial_segregation").n > 0;
  if (!tested) return j.finding(claim, false, Outcome::NotResolved, "no " + fmt(rpm) + " rpm run at volume ratio 1");
  const std::vector<double> change = c->values("change_radial_segregation");
  std::vector<double> aboveControl, se, seControl, seFill;
  for (const RunSummary* r : c->runs) {
    aboveControl.push_back(r->radialSegregation - r->shuffledRadialMean);
    se.push_back(r->radialSegregationSE);
    // Against one random deal of the frame: the window's error and the deals' spread.
    seControl.push_back(std::hypot(r->radialSegregationSE, r->shuffledRadialSd));
    seFill.push_back(r->shuffledRadialSd);  // one frame: a deal's spread is its sampling noise
  }
  const Interval fin = j.mean(c->values("radial_segregation"), rmsError(se));
  const Interval fill = j.mean(c->values("fill_radial_segregation"), rmsError(seFill));
  const Interval d = j.mean(change, rmsError(se));
  const Interval vsControl = j.mean(aboveControl, rmsError(seControl));
  if (d.n == 0)
    return j.finding(claim, false, Outcome::NotResolved,
                     "no fill baseline for the " + fmt(rpm) + " rpm runs (analysis.h5 older than it: analyze again)");
  const Outcome byChange = judge(d, sign), byControl = judge(vsControl, sign);
  const Outcome o = byChange == Outcome::Contradicted                                 ? Outcome::Contradicted
                    : byChange == Outcome::Reproduced && byControl == Outcome::Reproduced ? Outcome::Reproduced
                                                                                        : Outcome::NotResolved;
  return j.finding(claim, true, o,
                   "radial core index " + withInterval(fin) + " over " + std::to_string(fin.n) +
                       (fin.n == 1 ? " run" : " runs") + ", at the fill " + withInterval(fill) + ": change " +
                       withInterval(d) + ", final minus the shuffled-label control " + withInterval(vsControl) +
                       " (rule: the change " + (sign < 0 ? "< 0, small beads moved out" : "> 0, a small core formed") +
                       " and the final index " + (sign < 0 ? "below" : "above") +
                       " a random deal of the same positions, both resolved; contradicted when the change is "
                       "resolved the other way)");
}

Finding findingCataractingRatio(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::vector<const CaseSummary*> used;
  std::string ev;
  const auto groups = j.groupsIn(true, cataracting, 2);
  for (const auto& g : groups) {
    std::vector<double> x, y, se;
    std::string list;
    for (auto* c : g) {
      for (const RunSummary* r : c->runs) {
        x.push_back(c->volumeRatio);
        y.push_back(mOf(*r));
        se.push_back(r->weightedLaceyBulkGridMeanSE);
      }
      list += (list.empty() ? "" : ", ") + std::string("M(") + fmt(c->volumeRatio, "%.3g") +
              ") = " + withInterval(c->operator[]("weighted_lacey_bulk_grid_mean"));
    }
    const Interval s = j.slope(x, y, rmsError(se));
    const Interval family = j.slope(x, y, rmsError(se), holmLevel(groups.size()));
    outcomes.push_back(judge(s, +1) == Outcome::Reproduced ? Outcome::Reproduced
                       : judge(family, +1) == Outcome::Contradicted ? Outcome::Contradicted
                                                                    : Outcome::NotResolved);
    used.insert(used.end(), g.begin(), g.end());
    ev += fmt(g.front()->paperRpm) + " rpm: " + list + ", dM/d(ratio) = " + withInterval(s, "%.4f") + "; ";
  }
  if (outcomes.empty()) ev += "no speed has 2 cataracting volume ratios; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: slope > 0 resolved at every cataracting speed with >= 2 volume ratios" + holmNote(groups.size());
  if (!used.empty()) ev += "; " + gridNote(used);
  return j.finding("Cataracting regime: the degree of segregation decreases with decreasing volume ratio.",
                   !outcomes.empty(), combine(outcomes), ev);
}

// The paper's other half of the speed trend: at 56 and 80 rpm (its cataracting speeds) the
// segregation no longer falls with speed, and reverse segregation makes it "rather high". Per
// volume ratio, M(80) - M(56) (Welch): reproduced when the rise is resolved at every ratio,
// contradicted when a fall is resolved at the Holm family level, else not resolved.
Finding findingCataractingSpeedTrend(const Judge& j) {
  const char* claim = "Cataracting regime (56 and 80 rpm): the degree of segregation does not decrease with "
                      "increasing rotational speed.";
  std::vector<std::pair<const CaseSummary*, const CaseSummary*>> pairs;
  for (const auto& c : j.cases)
    if (same(c.paperRpm, 56))
      if (const CaseSummary* fast = j.find(80, c.volumeRatio)) pairs.push_back({&c, fast});
  std::vector<Outcome> outcomes;
  std::string ev;
  for (const auto& [slow, fast] : pairs) {
    std::vector<double> se;
    for (const CaseSummary* c : {slow, fast})
      for (const RunSummary* r : c->runs) se.push_back(r->weightedLaceyBulkGridMeanSE);
    const std::vector<double> a = fast->values("weighted_lacey_bulk_grid_mean"), b = slow->values("weighted_lacey_bulk_grid_mean");
    const Interval d = j.difference(a, b, rmsError(se));
    const Interval family = j.difference(a, b, rmsError(se), holmLevel(pairs.size()));
    outcomes.push_back(judge(d, +1) == Outcome::Reproduced ? Outcome::Reproduced
                       : judge(family, +1) == Outcome::Contradicted ? Outcome::Contradicted
                                                                    : Outcome::NotResolved);
    ev += "volume ratio " + fmt(slow->volumeRatio, "%.3g") + ": M(80) - M(56) = " + withInterval(d) + " (M(56) " +
          withInterval(slow->operator[]("weighted_lacey_bulk_grid_mean")) + ", M(80) " +
          withInterval(fast->operator[]("weighted_lacey_bulk_grid_mean")) + "); ";
  }
  if (pairs.empty()) ev += "no volume ratio has both 56 and 80 rpm; ";
  ev += "rule: M(80) - M(56) > 0 resolved at every volume ratio, contradicted when < 0 is resolved" +
        holmNote(pairs.size());
  return j.finding(claim, !pairs.empty(), combine(outcomes), ev);
}

// Equivalence (two one-sided tests at 5 %): the 90 % interval of the difference inside the margin.
Outcome equivalence(const Interval& d90, double margin) {
  if (!std::isfinite(d90.low) || !std::isfinite(d90.high)) return Outcome::NotResolved;
  if (d90.low > -margin && d90.high < margin) return Outcome::Reproduced;
  if (d90.low > margin || d90.high < -margin) return Outcome::Contradicted;
  return Outcome::NotResolved;
}

// An exponent of the speed judged for "about constant": the 90 % interval of the slope of a
// log-log fit inside +/- 0.5 (two one-sided tests at 5 %). 0.5 is the midpoint between the
// paper's claim (exponent 0) and the alternative it rules out (exponent 1, proportional to the
// speed); contradicted when the interval lies wholly outside at the Holm family level.
Outcome aboutConstant(const Interval& s90, const Interval& family90) {
  const Outcome e = equivalence(s90, 0.5);
  return e == Outcome::Reproduced ? Outcome::Reproduced
         : equivalence(family90, 0.5) == Outcome::Contradicted ? Outcome::Contradicted
                                                               : Outcome::NotResolved;
}

// Fig. 11: in the rolling and cascading regimes "shear rates do not vary much" with the speed.
// Per volume ratio, d ln(shear rate) / d ln(rpm) about 0 (aboutConstant): a layer of fixed depth
// sheared by the wall would give 1.
Finding findingShearRateTrend(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::string ev;
  const auto groups = j.groupsIn(false, flowing, 3);
  for (const auto& g : groups) {
    std::vector<double> x, y;
    logLogPoints(g, &RunSummary::activeLayerShearRate_1ps, x, y);
    // A run's shear rate has no window error of its own: one bed leaves it unresolved.
    const Interval s = j.slope(x, y, kNaNReport, 0.90);
    outcomes.push_back(aboutConstant(s, j.slope(x, y, kNaNReport, holmLevel(groups.size(), 0.10))));
    ev += "volume ratio " + fmt(g.front()->volumeRatio, "%.3g") + ": d ln(shear rate) / d ln(rpm) = " +
          withInterval(s, "%.3f") + " (90 %) over " + std::to_string(x.size()) + " runs at " + fmt(g.front()->paperRpm) +
          "-" + fmt(g.back()->paperRpm) + " rpm (" + fmt(g.front()->operator[]("active_layer_shear_rate_1ps").value, "%.3g") +
          " to " + fmt(g.back()->operator[]("active_layer_shear_rate_1ps").value, "%.3g") + " 1/s); ";
  }
  if (outcomes.empty()) ev += "no volume ratio has 3 rolling/cascading speeds; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: the exponent's 90 % interval inside +/- 0.5 at every volume ratio with >= 3 rolling/cascading speeds "
        "(0: constant, the paper; 1: proportional to the speed), contradicted when wholly outside" +
        holmNote(groups.size(), 0.10);
  return j.finding("Rolling and cascading regimes: the shear rate of the flowing layer does not vary much with the "
                   "rotational speed (Fig. 11).",
                   !outcomes.empty(), combine(outcomes), ev);
}

// "In the rolling and cascading regimes the time required to achieve a final segregation state is
// not significantly related to the rotational speed." Per volume ratio, the slope of the onset
// (revolutions) on ln(rpm) over the group's mean onset: the log-log exponent at the mean, which
// handles onsets of 0. About 0 (aboutConstant): a fixed number of revolutions; 1: a fixed time in
// seconds (onset revolutions in proportion to the speed). A run without a steady state blocks
// "reproduced" and is listed.
Finding findingSteadyStateSpeed(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::string ev, without;
  const auto groups = j.groupsIn(false, flowing, 3);
  for (const auto& g : groups) {
    std::vector<double> x, y;
    for (auto* c : g)
      for (const RunSummary* r : c->runs) {
        if (!std::isfinite(r->steadyStateOnsetRevolutions)) {
          without += (without.empty() ? "" : "; ") + r->run;
          continue;
        }
        x.push_back(std::log(c->paperRpm));
        y.push_back(r->steadyStateOnsetRevolutions);
      }
    const Interval mean = meanInterval(y);
    auto exponent = [&](double level) {
      Interval s = j.slope(x, y, kNaNReport, level);  // an onset has no window error
      for (double* v : {&s.value, &s.low, &s.high}) *v /= mean.value;
      return s;
    };
    Interval s;  // undefined without a positive mean onset
    s.value = s.low = s.high = kNaNReport;
    if (mean.value > 0) s = exponent(0.90);
    outcomes.push_back(mean.value > 0 ? aboutConstant(s, exponent(holmLevel(groups.size(), 0.10))) : Outcome::NotResolved);
    ev += "volume ratio " + fmt(g.front()->volumeRatio, "%.3g") + ": (d onset / d ln rpm) / mean onset = " +
          withInterval(s, "%.3f") + " (90 %) over " + std::to_string(y.size()) + " runs at " + fmt(g.front()->paperRpm) +
          "-" + fmt(g.back()->paperRpm) + " rpm (mean onset " + fmt(mean.value, "%.2f") + " rev); ";
  }
  Outcome o = combine(outcomes);
  if (!without.empty()) {
    ev += "without a steady state: " + without + "; ";
    if (o == Outcome::Reproduced) o = Outcome::NotResolved;
  }
  if (outcomes.empty()) ev += "no volume ratio has 3 rolling/cascading speeds; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: the exponent's 90 % interval inside +/- 0.5 at every volume ratio with >= 3 rolling/cascading speeds "
        "(0: a fixed number of revolutions, the paper; 1: a fixed time in seconds), contradicted when wholly outside, "
        "and every run reaches a steady state" + holmNote(groups.size(), 0.10);
  return j.finding("Rolling and cascading regimes: the time to the steady segregation state is not related to the "
                   "rotational speed.",
                   !outcomes.empty(), o, ev);
}

// Fig. 15: "at 56 rpm an impinging area where intense collisions occur does not emerge, whereas
// at 80 rpm" it does (volume ratio 1). On impingingAreaFraction (impinging.h), against a control:
// the share the same rule reads in the rolling/cascading runs of ratio 1, where no curtain lands
// (hot fringe cells, avalanche fronts). Reproduced when the 80 rpm share is resolved above both
// the 56 rpm share and the control; contradicted when the 56 rpm share is resolved above the
// 80 rpm one. A run's share has no window error: one bed leaves it unresolved.
Finding findingImpingingArea(const Judge& j) {
  const char* claim = "Cataracting: an impinging area of high granular temperature and low concentration at 80 rpm, "
                      "none at 56 rpm (volume ratio 1, Fig. 15).";
  const CaseSummary* slow = j.find(56, 1);
  const CaseSummary* fast = j.find(80, 1);
  const bool tested = slow && fast && fast->operator[]("impinging_area_fraction").n > 0 &&
                      slow->operator[]("impinging_area_fraction").n > 0;
  if (!tested)
    return j.finding(claim, false, Outcome::NotResolved, "needs runs at 56 and 80 rpm, volume ratio 1, with their "
                                                         "impinging area (analysis.h5 older than it: analyze again)");
  std::vector<double> control;
  for (const auto& c : j.cases)
    if (flowing(c.regime) && same(c.volumeRatio, 1))
      for (double v : c.values("impinging_area_fraction")) control.push_back(v);
  const std::vector<double> a = fast->values("impinging_area_fraction"), b = slow->values("impinging_area_fraction");
  const Interval at80 = j.mean(a, kNaNReport), at56 = j.mean(b, kNaNReport), floor = j.mean(control, kNaNReport);
  const Interval d = j.difference(a, b, kNaNReport), aboveControl = j.difference(a, control, kNaNReport);
  const Outcome o = judge(d, +1) == Outcome::Contradicted ? Outcome::Contradicted
                    : judge(d, +1) == Outcome::Reproduced && judge(aboveControl, +1) == Outcome::Reproduced
                        ? Outcome::Reproduced
                        : Outcome::NotResolved;
  return j.finding(claim, true, o,
                   "impinging share of the bed's cells: 80 rpm " + withInterval(at80, "%.4f") + ", 56 rpm " +
                       withInterval(at56, "%.4f") + ", difference " + withInterval(d, "%.4f") +
                       "; control (rolling/cascading runs of ratio 1, " + std::to_string(control.size()) + " runs) " +
                       withInterval(floor, "%.4f") + ", 80 rpm minus control " + withInterval(aboveControl, "%.4f") +
                       "; at 80 rpm the impinging cells' density over the median cell " +
                       fmt(fast->operator[]("impinging_relative_density").value, "%.2f") + ", the hottest cell " +
                       fmt(fast->operator[]("hottest_temperature_contrast").value, "%.3g") +
                       "x the active layer's temperature (56 rpm: " +
                       fmt(slow->operator[]("hottest_temperature_contrast").value, "%.3g") +
                       "x); rule: a cell is impinging when hotter than the active layer's mean and 3 T > |<v>|^2 "
                       "(impinging.h); reproduced when the 80 rpm share is resolved above the 56 rpm share and above "
                       "the control, contradicted when the 56 rpm share is resolved above the 80 rpm one");
}

Finding findingFlowingRatio(const Judge& j) {
  std::vector<Outcome> outcomes;
  std::vector<const CaseSummary*> used;
  std::string ev;
  const auto groups = j.groupsIn(true, flowing, 2);
  for (const auto& g : groups) {
    // M over its maximum sqrt(abar (1 - abar)): a random or a segregated bed reads more M at
    // ratio 1 (abar 1/2) than at 1/3 (abar 1/4) by composition alone.
    double sumNormalised = 0;
    int n = 0;
    std::vector<double> se;  // of M / Mmax, the window's error scaled as M is
    for (auto* c : {g.front(), g.back()})
      for (const RunSummary* r : c->runs) se.push_back(r->weightedLaceyBulkGridMeanSE * normalisedM(*r) / mOf(*r));
    for (auto* c : g)
      for (const RunSummary* r : c->runs)
        if (std::isfinite(normalisedM(*r))) sumNormalised += normalisedM(*r), ++n;
    const double margin = 0.25 * sumNormalised / std::max(n, 1);
    const std::vector<double> a = g.back()->values("weighted_lacey_bulk_normalised"),
                              b = g.front()->values("weighted_lacey_bulk_normalised");
    const Interval d = j.difference(a, b, rmsError(se), 0.90);
    const Interval family = j.difference(a, b, rmsError(se), holmLevel(groups.size(), 0.10));
    const Outcome e = equivalence(d, margin);
    outcomes.push_back(e == Outcome::Reproduced ? Outcome::Reproduced
                       : equivalence(family, margin) == Outcome::Contradicted ? Outcome::Contradicted
                                                                              : Outcome::NotResolved);
    used.insert(used.end(), g.begin(), g.end());
    ev += fmt(g.front()->paperRpm) + " rpm: M/Mmax(" + fmt(g.back()->volumeRatio, "%.3g") + ") - M/Mmax(" +
          fmt(g.front()->volumeRatio, "%.3g") + ") = " + withInterval(d, "%.4f") + " (90 %), margin +/- " +
          fmt(margin, "%.4f") + "; ";
  }
  if (outcomes.empty()) ev += "no speed has 2 rolling/cascading volume ratios; " + measuredRegimes(j.cases) + "; ";
  ev += "rule: equivalence of M / Mmax, Mmax = sqrt(abar (1 - abar)) the M of a fully segregated bed of that "
        "composition: the 90 % interval of the difference inside +/- 25 % of the speed's mean M / Mmax (two "
        "one-sided tests at 5 %), contradicted when wholly outside" + holmNote(groups.size(), 0.10);
  if (!used.empty()) ev += "; " + gridNote(used);
  return j.finding("Rolling and cascading regimes: the volume ratio has little influence on segregation.",
                   !outcomes.empty(), combine(outcomes), ev);
}

struct SteadyGroup {
  std::vector<double> revolutions, seconds;
  std::vector<std::string> without;  // runs with no steady state
  int runs = 0;
};

std::string steadyGroupText(const std::string& name, const SteadyGroup& g) {
  double sec = 0;
  for (double s : g.seconds) sec += s;
  Interval rev = meanInterval(g.revolutions);
  return name + " " + fmt(rev.value, "%.2f") + " rev (" + fmt(g.seconds.empty() ? kNaNReport : sec / g.seconds.size(), "%.2f") +
         " s) mean of " + std::to_string(g.revolutions.size()) + " of " + std::to_string(g.runs) + " runs";
}

Finding findingSteadyState(const Judge& j) {
  SteadyGroup cat, flow;
  for (const auto& c : j.cases) {
    SteadyGroup* g = c.regime == "cataracting" ? &cat : flowing(c.regime) ? &flow : nullptr;
    if (!g) continue;
    for (const RunSummary* r : c.runs) {
      ++g->runs;
      if (std::isfinite(r->steadyStateOnsetRevolutions)) {
        g->revolutions.push_back(r->steadyStateOnsetRevolutions);
        g->seconds.push_back(r->steadyStateOnset_s);
      } else {
        g->without.push_back(r->run + " (none within " + fmt(r->runRevolutions, "%.3g") + " rev = " +
                             fmt(r->runTime_s, "%.3g") + " s)");
      }
    }
  }
  const std::string claim = "The steady segregation state takes longer to reach in the cataracting regime.";
  if (cat.runs == 0 || flow.runs == 0)
    return j.finding(claim, false, Outcome::NotResolved,
                     "needs runs measured cataracting and runs measured rolling/cascading; " + measuredRegimes(j.cases));
  // One run has no error of its onset (one crossing, no window): 1 bed leaves it unresolved.
  const Interval d = j.difference(cat.revolutions, flow.revolutions, kNaNReport);
  Outcome o = judge(d, +1);
  const std::size_t missing = cat.without.size() + flow.without.size();
  if (o == Outcome::Reproduced && missing > 0) o = Outcome::NotResolved;  // "reach" is part of the claim
  std::string ev = steadyGroupText("cataracting", cat) + ", " + steadyGroupText("rolling/cascading", flow) +
                   "; difference " + withInterval(d, "%.2f") + " rev";
  if (missing > 0) {
    ev += "; without a steady state:";
    for (const auto* g : {&cat, &flow})
      for (const auto& w : g->without) ev += " " + w + ";";
    ev.pop_back();
  }
  ev += "; rule: difference > 0 resolved and every run reaches a steady state";
  return j.finding(claim, true, o, ev);
}

Judge judgeFor(std::span<const RunSummary> runs) {
  Judge j;
  j.cases = summariseCases(runs);
  std::size_t most = 0;
  for (const auto& c : j.cases) most = std::max(most, c.runs.size());
  j.single = most <= 1;
  return j;
}

// Cases that share a speed and a volume ratio differ in another key (a friction or stiffness
// sweep): the paper's findings compare speeds and ratios only, and would pair those cases as if
// they were two ratios. Returns their labels, empty when every case has its own pair.
std::string casesSharingSpeedAndRatio(const Judge& j) {
  std::string shared;
  for (std::size_t a = 0; a < j.cases.size(); ++a)
    for (std::size_t b = a + 1; b < j.cases.size(); ++b)
      if (same(j.cases[a].paperRpm, j.cases[b].paperRpm) && same(j.cases[a].volumeRatio, j.cases[b].volumeRatio))
        shared += (shared.empty() ? "" : "; ") + j.cases[a].caseLabel + " and " + j.cases[b].caseLabel;
  return shared;
}

std::vector<Finding> findingsAtOneLevel(const Judge& j) {
  std::vector<Finding> f = {
      findingSpeedTrend(j),
      findingRadialSign(j, 80, -1, "Reverse segregation (small beads at the periphery) at 80 rpm, volume ratio 1."),
      findingRadialSign(j, 56, +1, "No reverse segregation at 56 rpm, volume ratio 1 (small beads stay in the core)."),
      findingCataractingRatio(j), findingFlowingRatio(j), findingSteadyState(j), findingTemperatureTrend(j),
      findingCataractingSpeedTrend(j), findingShearRateTrend(j), findingSteadyStateSpeed(j),
      findingImpingingArea(j)};
  if (const std::string shared = casesSharingSpeedAndRatio(j); !shared.empty())
    for (Finding& x : f) {
      x.verdict = "not tested";
      x.evidence = "the study's cases differ in a key other than speed and volume ratio (" + shared +
                   "), which the paper's findings do not vary; compare those cases in cases.csv";
    }
  return f;
}

bool isSpeedOrRatioKey(const std::string& key) {
  return key == "drum.paper_rpm" || key == "drum.rpm" || key == "fill.volume_ratio";
}

// A case's level of the study's other axes (a friction, a stiffness): its matrix point without
// the speed and the volume ratio, which the paper's findings vary. "" without other axes.
std::string otherAxesLevel(const CaseSummary& c) {
  std::string t;
  for (const auto& [key, value] : c.point)
    if (!isSpeedOrRatioKey(key)) t += (t.empty() ? "" : " ") + key + "=" + value;
  return t;
}

// A level's name: what its case label sets beside speed and ratio ("friction_particle=0.2",
// "kn_Npm=800 dt_s=auto"), "the base" where it sets nothing else.
std::string levelName(const CaseSummary& c) {
  std::string name, word;
  std::istringstream words(c.caseLabel);
  while (words >> word)
    if (word.rfind("paper_rpm=", 0) != 0 && word.rfind("rpm=", 0) != 0 && word.rfind("volume_ratio=", 0) != 0)
      name += (name.empty() ? "" : " ") + word;
  return name.empty() || name == "base" ? "the base" : name;
}

// The cases split by their level of the other axes (equal matrix point but for speed and ratio),
// in the study's order, each named: each level a study of speed and ratio alone.
std::vector<std::pair<std::string, Judge>> levelsOfOtherAxes(const Judge& j) {
  std::vector<std::pair<std::string, Judge>> levels;
  std::vector<std::string> keys;  // otherAxesLevel() of each level
  for (const CaseSummary& c : j.cases) {
    const std::string level = otherAxesLevel(c);
    const auto at = std::find(keys.begin(), keys.end(), level);
    if (at == keys.end()) {
      keys.push_back(level);
      levels.push_back({levelName(c), Judge{{}, j.single}});
    }
    levels[static_cast<std::size_t>(std::find(keys.begin(), keys.end(), level) - keys.begin())].second.cases.push_back(c);
  }
  return levels;
}

// With other axes the paper's findings are judged within one level of them, where only speed
// and ratio vary: the first level in the study's order (the base of a `cases` list, listed
// first), and each other level's verdict beside it.
std::vector<Finding> findingsOf(const Judge& j) {
  const auto levels = levelsOfOtherAxes(j);
  if (levels.size() <= 1) return findingsAtOneLevel(j);
  std::vector<Finding> f = findingsAtOneLevel(levels.front().second);
  std::vector<std::vector<Finding>> others;
  for (std::size_t l = 1; l < levels.size(); ++l) others.push_back(findingsAtOneLevel(levels[l].second));
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::string rest;
    for (std::size_t l = 1; l < levels.size(); ++l)
      rest += (rest.empty() ? "" : "; ") + levels[l].first + ": " + others[l - 1][i].verdict;
    f[i].evidence = "judged within " + levels.front().first + " (the first level of the study's axes beside speed "
                    "and volume ratio; speeds and ratios are compared within one level only): " + f[i].evidence +
                    ". The other levels, each judged alone by the same rule: " + rest;
  }
  return f;
}

}  // namespace

std::vector<Finding> paperFindings(std::span<const RunSummary> runs) {
  return findingsOf(judgeFor(runs));
}

namespace {

std::string caseValue(const CaseSummary* c, const std::string& q, const char* f) {
  if (!c) return "no run";
  const Interval& i = c->operator[](q);
  return withInterval(i, f) + " (" + std::to_string(i.n) + (i.n == 1 ? " run)" : " runs)");
}

}  // namespace

namespace {

// How deep the beads pressed, per run, and a flag under the verdicts for runs past the bound.
void writeOverlaps(std::ostream& out, std::span<const RunSummary> runs) {
  std::string flagged;
  double worst = 0;
  for (const RunSummary& r : runs) {
    if (std::isfinite(r.maxOverlapFraction)) worst = std::max(worst, r.maxOverlapFraction);
    if (r.maxOverlapFraction > kOverlapFlagFraction)
      flagged += (flagged.empty() ? "" : ", ") + r.run + " (" + fmt(100 * r.maxOverlapFraction, "%.1f") + " %)";
  }
  out << "\n"
      << (flagged.empty() ? "No run pressed beyond " + fmt(100 * kOverlapFlagFraction, "%g") +
                                " % of the smaller radius (largest overlap " + fmt(100 * worst, "%.2f") + " %)."
                          : "**Flag: overlaps beyond " + fmt(100 * kOverlapFlagFraction, "%g") +
                                " % of the smaller radius** in " + flagged +
                                ": the verdicts that use these runs rest on a contact law far outside its usual range.")
      << "\n\n## Overlaps\n\nThe deepest contact of each run (bead-bead or bead-wall, frames after the fill) and "
         "the 99.9th percentile, relative to the smaller radius (summary.csv: max_overlap_fraction, "
         "overlap_p999_fraction).\n\n| run | largest (%) | 99.9th percentile (%) |\n|---|---|---|\n";
  for (const RunSummary& r : runs)
    out << "| " << r.run << " | " << fmt(100 * r.maxOverlapFraction, "%.2f") << " | "
        << fmt(100 * r.overlapP999Fraction, "%.2f") << " |\n";
}

}  // namespace

void writePaperComparison(std::ostream& out, std::span<const RunSummary> runs) {
  const Judge j = judgeFor(runs);
  // No heading of its own: the page it goes into has the one H1 (figures.cpp).
  out << "M is the weighted Lacey index of eq. 8 (with its square): the weighted standard deviation of the cell "
         "small-particle fraction, 0 = perfectly mixed, averaged over the grid offsets of analysis.grid_offsets. "
         "Volume ratio is small : big. Numbers are case means with their 95 % interval in brackets (cases.csv).\n\n";
  std::string undefinedM;
  for (const RunSummary& r : runs)
    if (std::isnan(r.weightedLaceyBulkGridMean) || std::isnan(r.weightedLaceySurfaceGridMean))
      undefinedM += (undefinedM.empty() ? "" : ", ") + r.run;
  if (!undefinedM.empty())
    out << "M is undefined (no grid cell holds analysis.min_occupancy equivalent small beads, so no cell qualifies; "
           "empty in summary.csv) for the runs: "
        << undefinedM << ". They take no part in the findings that need M.\n\n";
  const auto levels = levelsOfOtherAxes(j);
  const Judge base = j.cases.empty() ? j : levels.front().second;
  out << "## Numbers the paper gives\n\n";
  if (levels.size() > 1) out << "At " << levels.front().first << " (the first level of the study's other axes).\n\n";
  out << "| quantity | ours | paper (simulation) | paper (experiment) |\n|---|---|---|---|\n";
  const CaseSummary* c2 = base.find(2, 1);
  out << "| dynamic repose angle, 2 rpm, ratio 1 (deg) | " << caseValue(c2, "repose_angle_deg", "%.1f")
      << " | 33.5 | 34.5 |\n";
  out << "| sun-pattern petals, 2 rpm, ratio 1 | " << caseValue(c2, "petals", "%.1f") << " | 7 | 7 |\n";
  out << "| radial segregation index, 80 rpm, ratio 1 (< 0: reverse) | "
      << caseValue(base.find(80, 1), "radial_segregation", "%.3f") << " | reverse | reverse |\n\n";
  out << "## Flow regime, measured from the frames\n\n"
      << "Each run's regime from its own frames (regime_measure.h: beads in free flight, frames with the bed at rest, "
         "the bend of the free surface, beads carried over the top), beside the paper's classification and the "
         "regimes whose Froude band holds the run's Froude number (Mellmann 2001, Table 1).\n\n"
      << "| paper rpm | Froude | ours (runs) | paper | agree | Froude band (Mellmann 2001) |\n|---|---|---|---|---|---|\n";
  const struct {
    double rpm;
    const char* regime;
  } paperRegimes[] = {{2, "slumping"}, {4, "rolling"}, {8, "cascading"}, {16, "cascading"},
                      {32, "cascading"}, {56, "cataracting"}, {80, "cataracting"}};
  for (const auto& pr : paperRegimes) {
    std::string majority;
    double froude = kNaNReport;
    const std::string votes = regimeVotes(j.cases, pr.rpm, majority, froude);
    if (votes.empty()) continue;
    out << "| " << fmt(pr.rpm) << " | " << fmt(froude, "%.3g") << " | " << votes << " | " << pr.regime << " | "
        << (majority == pr.regime ? "yes" : majority.find(pr.regime) != std::string::npos ? "not resolved" : "no") << " | " << froudeBandRegimes(froude) << " |\n";
  }
  out << (j.single ? "\n## Uncertainty of one bed\n\n" : "\n## Bed-to-bed noise\n\n");
  if (j.single) {
    double m = 0, r = 0;
    int n = 0;
    for (const RunSummary& x : runs)
      if (std::isfinite(x.weightedLaceyBulkGridMeanSE) && std::isfinite(x.radialSegregationSE))
        m += x.weightedLaceyBulkGridMeanSE * x.weightedLaceyBulkGridMeanSE,
            r += x.radialSegregationSE * x.radialSegregationSE, ++n;
    out << "1 bed per case: no bed-to-bed spread is measured. The intervals use each run's batch-means standard error "
           "of its steady-state window (summary.csv: *_se), root mean square over the runs: M "
        << fmt(n ? std::sqrt(m / n) : kNaNReport, "%.4f") << ", radial index "
        << fmt(n ? std::sqrt(r / n) : kNaNReport, "%.4f")
        << "; the steady-state onset has none (one crossing per run), so its finding needs replicates.\n\n";
  } else {
    out << "Pooled standard deviation between the replicates of a case: M "
        << fmt(pooledSd(j.cases, "weighted_lacey_bulk_grid_mean"), "%.4f") << ", radial index "
        << fmt(pooledSd(j.cases, "radial_segregation"), "%.4f") << ", steady state "
        << fmt(pooledSd(j.cases, "steady_state_onset_revolutions"), "%.3f") << " rev, repose angle "
        << fmt(pooledSd(j.cases, "repose_angle_deg"), "%.2f") << " deg.\n\n";
  }
  out << "## The paper's findings\n\n| finding | verdict | evidence |\n|---|---|---|\n";
  for (const Finding& f : findingsOf(j))
    out << "| " << f.claim << " | " << f.verdict << " | " << f.evidence << " |\n";
  writeOverlaps(out, runs);
}

}  // namespace drumseg::analysis
