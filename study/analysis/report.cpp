#include "study/analysis/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <sstream>

namespace drumseg::analysis {
namespace {

std::string fmt(double v, const char* f = "%.6g") {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// CSV field: quoted when it holds a comma, quote or newline.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); }

bool flowing(const RunSummary& r) { return r.regime == "rolling" || r.regime == "cascading"; }

// Spearman rank correlation (average ranks for ties).
double spearman(std::vector<double> x, std::vector<double> y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < idx.size();) {
      std::size_t j = i;
      while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * (i + j);
      i = j + 1;
    }
    return r;
  };
  const auto rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = (n - 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - mx);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - mx) * (ry[i] - mx);
  }
  return (sxx > 0 && syy > 0) ? sxy / std::sqrt(sxx * syy) : std::nan("");
}

const RunSummary* find(std::span<const RunSummary> runs, double rpm, double ratio) {
  for (const auto& r : runs)
    if (same(r.rpm, rpm) && same(r.volumeRatio, ratio)) return &r;
  return nullptr;
}

Finding verdict(std::string claim, bool tested, bool ok, std::string evidence) {
  return {std::move(claim), !tested ? "not tested" : (ok ? "reproduced" : "not reproduced"),
          std::move(evidence)};
}

}  // namespace

std::string summaryCsvHeader() {
  return "run,case,replicate,rpm,volume_ratio,froude,regime,airborne_fraction,rest_fraction,"
         "surface_bend_deg,carried_fraction,repose_angle_deg,repose_spread_deg,"
         "weighted_lacey_bulk,weighted_lacey_surface,weighted_lacey_bulk_grid_mean,"
         "weighted_lacey_bulk_grid_spread,weighted_lacey_surface_grid_mean,"
         "weighted_lacey_surface_grid_spread,lacey_bulk,lacey_surface,petals,"
         "radial_segregation,active_layer_thickness_m,steady_state_time_s,"
         "steady_state_revolutions,run_revolutions,run_time_s";
}

std::string summaryCsvRow(const RunSummary& r) {
  std::ostringstream s;
  s << csvField(r.run) << ',' << csvField(r.caseLabel) << ',' << r.replicate << ','
    << fmt(r.rpm) << ',' << fmt(r.volumeRatio) << ',' << fmt(r.froude) << ','
    << csvField(r.regime) << ',' << fmt(r.airborneFraction) << ',' << fmt(r.restFraction) << ','
    << fmt(r.surfaceBend_deg) << ',' << fmt(r.carriedFraction) << ',' << fmt(r.reposeAngle_deg)
    << ',' << fmt(r.reposeSpread_deg) << ',' << fmt(r.weightedLaceyBulk) << ','
    << fmt(r.weightedLaceySurface) << ',' << fmt(r.weightedLaceyBulkGridMean) << ','
    << fmt(r.weightedLaceyBulkGridSpread) << ',' << fmt(r.weightedLaceySurfaceGridMean) << ','
    << fmt(r.weightedLaceySurfaceGridSpread) << ',' << fmt(r.laceyBulk) << ','
    << fmt(r.laceySurface) << ',' << r.petals << ',' << fmt(r.radialSegregation) << ','
    << fmt(r.activeLayerThickness_m) << ',' << fmt(r.steadyStateTime_s) << ','
    << fmt(r.steadyStateRevolutions) << ',' << fmt(r.runRevolutions) << ',' << fmt(r.runTime_s);
  return s.str();
}

void writeSummaryCsv(std::ostream& out, std::span<const RunSummary> runs) {
  out << summaryCsvHeader() << '\n';
  for (const auto& r : runs) out << summaryCsvRow(r) << '\n';
}

std::vector<Finding> paperFindings(std::span<const RunSummary> runs) {
  std::vector<Finding> out;
  // Groups by volume ratio and by rpm (keys rounded to tolerate float noise).
  std::map<long long, std::vector<const RunSummary*>> byRatio, byRpm;
  for (const auto& r : runs) {
    byRatio[std::llround(r.volumeRatio * 1e6)].push_back(&r);
    byRpm[std::llround(r.rpm * 1e6)].push_back(&r);
  }

  {  // 1
    bool tested = false, ok = true;
    std::string ev;
    for (auto& [key, group] : byRatio) {
      std::vector<const RunSummary*> g;
      for (auto* r : group)
        if (flowing(*r) && !std::isnan(r->weightedLaceyBulk)) g.push_back(r);
      if (g.size() < 3) continue;
      std::sort(g.begin(), g.end(), [](auto a, auto b) { return a->rpm < b->rpm; });
      std::vector<double> rpm, m;
      for (auto* r : g) {
        rpm.push_back(r->rpm);
        m.push_back(r->weightedLaceyBulk);
      }
      const double rho = spearman(rpm, m);
      const bool thisOk = rho <= -0.5 && m.back() < m.front();
      tested = true;
      ok = ok && thisOk;
      ev += "volume ratio " + fmt(g.front()->volumeRatio, "%.3g") + ": Spearman(rpm, M) = " +
            fmt(rho, "%.2f") + ", M from " + fmt(m.front(), "%.3f") + " (" +
            fmt(rpm.front()) + " rpm) to " + fmt(m.back(), "%.3f") + " (" + fmt(rpm.back()) +
            " rpm); ";
    }
    ev += "rule: Spearman <= -0.5 and M(fastest) < M(slowest), >= 3 rolling/cascading runs";
    out.push_back(verdict("Rolling and cascading regimes: the degree of segregation decreases "
                          "with increasing rotational speed.",
                          tested, ok, ev));
  }
  {  // 2, 3
    const RunSummary* r80 = find(runs, 80, 1);
    const bool t80 = r80 && !std::isnan(r80->radialSegregation);
    out.push_back(verdict(
        "Reverse segregation (small beads at the periphery) at 80 rpm, volume ratio 1.", t80,
        t80 && r80->radialSegregation < 0,
        t80 ? "radial segregation index " + fmt(r80->radialSegregation, "%.3f") +
                  " (rule: < 0 means small beads outside)"
            : "no 80 rpm run at volume ratio 1"));
    const RunSummary* r56 = find(runs, 56, 1);
    const bool t56 = r56 && !std::isnan(r56->radialSegregation);
    out.push_back(verdict(
        "No reverse segregation at 56 rpm, volume ratio 1 (small beads stay in the core).", t56,
        t56 && r56->radialSegregation > 0,
        t56 ? "radial segregation index " + fmt(r56->radialSegregation, "%.3f") +
                  " (rule: > 0 means a small core)"
            : "no 56 rpm run at volume ratio 1"));
  }
  {  // 4, 5
    bool tested4 = false, ok4 = true, tested5 = false, ok5 = true;
    std::string ev4, ev5;
    for (auto& [key, group] : byRpm) {
      std::vector<const RunSummary*> g;
      for (auto* r : group)
        if (!std::isnan(r->weightedLaceyBulk)) g.push_back(r);
      if (g.size() < 2) continue;
      std::sort(g.begin(), g.end(), [](auto a, auto b) { return a->volumeRatio < b->volumeRatio; });
      std::string list;
      double lo = g.front()->weightedLaceyBulk, hi = lo, sum = 0;
      bool increasing = true;
      for (std::size_t i = 0; i < g.size(); ++i) {
        const double m = g[i]->weightedLaceyBulk;
        lo = std::min(lo, m);
        hi = std::max(hi, m);
        sum += m;
        if (i > 0 && !(m > g[i - 1]->weightedLaceyBulk)) increasing = false;
        list += (i ? ", " : "") + std::string("M(") + fmt(g[i]->volumeRatio, "%.3g") + ") = " +
                fmt(m, "%.3f");
      }
      const std::string head = fmt(g.front()->rpm) + " rpm: " + list;
      if (g.front()->regime == "cataracting") {
        tested4 = true;
        ok4 = ok4 && increasing;
        ev4 += head + "; ";
      } else if (flowing(*g.front())) {
        const double rel = (hi - lo) / (sum / g.size());
        tested5 = true;
        ok5 = ok5 && rel <= 0.25;
        ev5 += head + " (range/mean " + fmt(rel, "%.2f") + "); ";
      }
    }
    out.push_back(verdict(
        "Cataracting regime: the degree of segregation decreases with decreasing volume ratio.",
        tested4, ok4, ev4 + "rule: M strictly increasing with the volume ratio at each rpm"));
    out.push_back(verdict(
        "Rolling and cascading regimes: the volume ratio has little influence on segregation.",
        tested5, ok5, ev5 + "rule: range of M over the volume ratios <= 25% of its mean"));
  }
  {  // 6
    double sumC = 0, sumF = 0;
    int nC = 0, nF = 0;
    for (const auto& r : runs) {
      if (std::isnan(r.steadyStateRevolutions)) continue;
      if (r.regime == "cataracting") {
        sumC += r.steadyStateRevolutions;
        ++nC;
      } else if (flowing(r)) {
        sumF += r.steadyStateRevolutions;
        ++nF;
      }
    }
    const bool tested = nC > 0 && nF > 0;
    out.push_back(verdict(
        "The steady segregation state takes longer to reach in the cataracting regime.", tested,
        tested && sumC / nC > sumF / nF,
        tested ? "mean steady-state revolutions: cataracting " + fmt(sumC / nC, "%.2f") + " (" +
                     std::to_string(nC) + " runs), rolling/cascading " +
                     fmt(sumF / nF, "%.2f") + " (" + std::to_string(nF) + " runs)"
               : "needs runs in both groups with a steady state"));
  }
  return out;
}

void writePaperComparison(std::ostream& out, std::span<const RunSummary> runs) {
  out << "# Comparison with the paper\n\n"
      << "M is the weighted Lacey index of eq. 8 (with its square): the weighted standard "
         "deviation of the cell small-particle fraction, 0 = perfectly mixed. Volume ratio is "
         "small : big.\n\n";
  out << "## Numbers the paper gives\n\n"
      << "| quantity | ours | paper (simulation) | paper (experiment) |\n"
      << "|---|---|---|---|\n";
  const RunSummary* r2 = find(runs, 2, 1);
  out << "| dynamic repose angle, 2 rpm, ratio 1 (deg) | "
      << (r2 ? fmt(r2->reposeAngle_deg, "%.1f") + " +/- " + fmt(r2->reposeSpread_deg, "%.1f")
             : std::string("no run"))
      << " | 33.5 | 34.5 |\n";
  out << "| sun-pattern petals, 2 rpm, ratio 1 | "
      << (r2 ? std::to_string(r2->petals) : std::string("no run")) << " | 7 | 7 |\n";
  const struct {
    double rpm;
    const char* regime;
  } paperRegimes[] = {{2, "slumping"},    {4, "rolling"},      {8, "cascading"},
                      {16, "cascading"},  {32, "cascading"},   {56, "cataracting"},
                      {80, "cataracting"}};
  for (const auto& pr : paperRegimes) {
    const RunSummary* any = nullptr;
    for (const auto& r : runs)
      if (same(r.rpm, pr.rpm)) any = &r;
    out << "| flow regime, " << fmt(pr.rpm) << " rpm | "
        << (any ? any->regime + " (Fr = " + fmt(any->froude, "%.3g") + ")" : std::string("no run"))
        << " | " << pr.regime << " | " << pr.regime << " |\n";
  }
  const RunSummary* r80 = find(runs, 80, 1);
  out << "| radial segregation index, 80 rpm, ratio 1 (< 0: reverse) | "
      << (r80 ? fmt(r80->radialSegregation, "%.3f") : std::string("no run"))
      << " | reverse | reverse |\n\n";
  out << "## The paper's findings\n\n| finding | verdict | evidence |\n|---|---|---|\n";
  for (const Finding& f : paperFindings(runs))
    out << "| " << f.claim << " | " << f.verdict << " | " << f.evidence << " |\n";
}

}  // namespace drumseg::analysis
