// The quantities against each matrix key beside speed and volume ratio (a friction, a stiffness,
// a rolling coefficient): a figure per key and quantity, x the key's value, a line per
// combination of the other axes (per speed, say) through the case means, bands their 95 %
// interval over the replicates (cases.csv).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "render/chart.h"
#include "study/figures/figure_set.h"

namespace drumseg::study::figures {
namespace fs = std::filesystem;
namespace an = drumseg::analysis;

namespace {

std::string valueOf(const an::CaseSummary& c, const std::string& key) {
  for (const auto& [k, v] : c.point)
    if (k == key) return v;
  return "";
}

bool isNumber(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0' && std::isfinite(out);
}

// Every case of the study gives the key a number (not a model name).
bool numericAxis(const FigureContext& c, const std::string& key) {
  double v = 0;
  return !c.cases.empty() &&
         std::all_of(c.cases.begin(), c.cases.end(), [&](const auto& cs) { return isNumber(valueOf(cs, key), v); });
}

// The keys set together with `key` in an entry of `cases` (a stiffness and its time step).
std::vector<std::string> linkedKeys(const StudySpec& study, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& set : study.caseKeySets)
    if (std::find(set.begin(), set.end(), key) != set.end())
      for (const auto& k : set)
        if (k != key && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  return out;
}

// A key follows another when every case entry that sets it sets that other numeric key too, and
// that key comes first (a time step set to auto with a stiffness follows the stiffness wherever
// it is written): its figures would be the other key's again.
bool followsAnother(const FigureContext& c, const std::string& key) {
  const auto& keys = c.study.matrixKeys;
  auto rank = [&](const std::string& k) {
    return k == "integration.dt_s" ? keys.size() : static_cast<std::size_t>(std::find(keys.begin(), keys.end(), k) - keys.begin());
  };
  bool inCases = false;
  for (const auto& set : c.study.caseKeySets) {
    if (std::find(set.begin(), set.end(), key) == set.end()) continue;
    inCases = true;
    const bool led = std::any_of(set.begin(), set.end(), [&](const std::string& k) {
      return k != key && !isSpeedOrRatioKey(k) && numericAxis(c, k) && rank(k) < rank(key);
    });
    if (!led) return false;
  }
  return inCases;
}

// The cases grouped into lines for the figures against `key`: cases equal in every matrix key
// but `key` and its linked keys share a line; lines of fewer than two values are left out.
struct Line {
  std::vector<std::pair<std::string, std::string>> rest;  // the other keys' values
  std::vector<const an::CaseSummary*> cases;              // sorted by the key's value
};

std::vector<Line> linesAgainst(const FigureContext& c, const std::string& key) {
  std::vector<std::string> skip = linkedKeys(c.study, key);
  skip.push_back(key);
  std::vector<Line> lines;
  for (const auto& cs : c.cases) {
    Line probe;
    for (const auto& kv : cs.point)
      if (std::find(skip.begin(), skip.end(), kv.first) == skip.end()) probe.rest.push_back(kv);
    auto at = std::find_if(lines.begin(), lines.end(), [&](const Line& l) { return l.rest == probe.rest; });
    if (at == lines.end()) at = lines.insert(lines.end(), probe);
    at->cases.push_back(&cs);
  }
  auto x = [&](const an::CaseSummary* cs) { return std::strtod(valueOf(*cs, key).c_str(), nullptr); };
  for (Line& l : lines) std::sort(l.cases.begin(), l.cases.end(), [&](auto* a, auto* b) { return x(a) < x(b); });
  std::erase_if(lines, [](const Line& l) { return l.cases.size() < 2; });
  return lines;
}

// A line's legend: the values of the keys that differ between the lines ("2 rpm", "ratio 1/2").
std::string lineLabel(const std::vector<Line>& lines, const Line& line) {
  std::string label;
  for (std::size_t i = 0; i < line.rest.size(); ++i) {
    const std::string& key = line.rest[i].first;  // no structured binding: clang 14 cannot capture one
    const std::string& value = line.rest[i].second;
    const bool varies = std::any_of(lines.begin(), lines.end(), [&](const Line& l) { return l.rest[i].second != value; });
    if (!varies) continue;
    const std::string part = key == "drum.paper_rpm" || key == "drum.rpm" ? value + " rpm"
                             : key == "fill.volume_ratio"                ? "ratio " + ratioText(std::stod(value))
                                                                         : an::changeText({{key, value}});
    label += (label.empty() ? "" : ", ") + part;
  }
  return label.empty() ? "all cases" : label;
}

// The keys whose values tell the lines apart, for the caption ("drum.paper_rpm").
std::string linesBy(const std::vector<Line>& lines) {
  std::string by;
  if (lines.empty()) return by;
  for (std::size_t i = 0; i < lines.front().rest.size(); ++i) {
    const std::string& v = lines.front().rest[i].second;
    if (std::any_of(lines.begin(), lines.end(), [&](const Line& l) { return l.rest[i].second != v; }))
      by += (by.empty() ? "" : ", ") + lines.front().rest[i].first;
  }
  return by.empty() ? "one line (the other axes at their base values)" : "a line per " + by;
}

struct AxisQuantity {
  const char* stem;      // file name: <stem>_vs_<key>.png
  const char* title;     // panel title and caption
  const char* yTitle;
  const char* quantity;  // cases.csv quantity
  const char* surface;   // drawn dashed beside it ("" for none)
  double yMin, yMax;     // NaN: automatic
};

const AxisQuantity kQuantities[] = {
    {"repose_angle", "Dynamic angle of repose", "dynamic angle of repose (degrees)", "repose_angle_deg", "", kNaN, kNaN},
    {"final_index", "Steady-state mixing index M (grid mean), bulk solid, surface dashed",
     "steady-state weighted Lacey index M", "weighted_lacey_bulk_grid_mean", "weighted_lacey_surface_grid_mean", 0, kNaN},
    {"radial_segregation", "Radial core index (> 0 small core, < 0 reverse)", "radial core-segregation index",
     "radial_segregation", "", -1, 1},
    {"free_flight", "Beads in ballistic free flight over the burst", "share of beads in free flight",
     "free_flight_fraction", "", 0, kNaN},
    {"active_layer_temperature", "Granular temperature of the active layer", "granular temperature (m^2/s^2)",
     "active_layer_temperature_m2ps2", "", 0, kNaN},
    {"active_layer_shear_rate", "Shear rate of the active layer", "shear rate (1/s)", "active_layer_shear_rate_1ps",
     "", 0, kNaN},
};

// One series through the lines' cases: x the key's value, y the case mean, band its interval.
render::Series lineSeries(const Line& line, const std::string& key, const std::string& quantity,
                          const std::string& label, std::size_t colour, bool dashed) {
  render::Series s(label, {}, {});
  for (const an::CaseSummary* cs : line.cases) {
    const an::Interval& i = (*cs)[quantity];
    s.x.push_back(std::strtod(valueOf(*cs, key).c_str(), nullptr));
    s.y.push_back(i.value);
    if (!dashed) s.low.push_back(i.low), s.high.push_back(i.high);
  }
  s.colour = paletteColour(colour);
  s.dashed = dashed;
  s.markers = true;
  return s;
}

render::ChartPanel panelAgainst(const std::string& key, const AxisQuantity& q, const std::vector<Line>& lines) {
  render::ChartPanel panel;
  panel.title = q.title;
  panel.x.title = key;
  panel.y.title = q.yTitle;
  panel.y.min = q.yMin;
  panel.y.max = q.yMax;
  double lo = INFINITY, hi = 0;
  for (const Line& l : lines)
    for (const an::CaseSummary* cs : l.cases) {
      const double x = std::strtod(valueOf(*cs, key).c_str(), nullptr);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
  panel.x.logScale = lo > 0 && hi > 10 * lo;  // a stiffness over decades
  const bool surfaceToo = *q.surface != '\0';
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string label = lineLabel(lines, lines[k]);
    panel.series.push_back(lineSeries(lines[k], key, q.quantity, (surfaceToo ? "bulk, " : "") + label, k, false));
    if (surfaceToo) panel.series.push_back(lineSeries(lines[k], key, q.surface, "surface, " + label, k, true));
  }
  return panel;
}

std::string fileKey(const std::string& key) {
  std::string s = key;
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

}  // namespace

std::vector<std::string> drawnAxes(const FigureContext& c) {
  std::vector<std::string> keys;
  for (const std::string& key : otherAxes(c.study))
    if (numericAxis(c, key) && !followsAnother(c, key) && !linesAgainst(c, key).empty()) keys.push_back(key);
  return keys;
}

std::vector<FigureFile> againstOtherAxes(FigureContext& c) {
  std::vector<FigureFile> files;
  for (const std::string& key : drawnAxes(c)) {
    const std::vector<Line> lines = linesAgainst(c, key);
    const std::vector<std::string> linked = linkedKeys(c.study, key);
    std::string with;
    for (const auto& k : linked) with += (with.empty() ? "" : ", ") + k;
    for (const AxisQuantity& q : kQuantities) {
      const bool logX = panelAgainst(key, q, lines).x.logScale;
      files.push_back(
          {std::string(q.stem) + "_vs_" + fileKey(key) + ".png",
           std::string(q.title) + " against " + key + (logX ? " (log axis)" : "") + ", " + linesBy(lines) +
               "; each line joins cases that differ in this key alone" +
               (with.empty() ? "" : " (and " + with + ", set with it)") + "." + c.bandNote + c.speedNote,
           [key, q, lines](render::OffscreenContext& gl, const fs::path& p) {
             render::writeChart(gl, panelAgainst(key, q, lines), 1200, 800, p);
           }});
    }
  }
  return files;
}

}  // namespace drumseg::study::figures
