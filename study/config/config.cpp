#include "study/config/config.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>

#include "engine/contact_model.h"
#include "engine/numerics_version.h"
#include "engine/simulation.h"
#include "study/analysis/mixing.h"
#include "study/config/hash.h"
#include "study/config/study_limits.h"

namespace drumseg::study {
namespace fs = std::filesystem;

std::string Location::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line);
}

std::string formatNumber(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string engineVersion() {
#ifdef DRUMSEG_VERSION
  return DRUMSEG_VERSION;
#else
  return "unversioned";
#endif
}

std::string gitRevision() {
#ifdef DRUMSEG_GIT_REVISION
  return DRUMSEG_GIT_REVISION;
#else
  return "unknown";
#endif
}

namespace {

enum class Type { Number, Integer, Unsigned, Text };
// Bed: hashed into the bed id (and so into every run id using it). Run: run id only.
// Analysis: neither (changing it reruns only analyses). Study: how the study expands into runs
// (in no id and in no run file; only in study files, never swept by the matrix).
// Bed and Run keys are the physics: the ids hash them. Execution keys say how a run is computed,
// not what (the bits do not depend on them): the files carry them, the ids do not.
// Bed: in the bed's and the run's ids; Run: in the run's id; Execution: how beds and runs are
// computed (bed and run files, no id); RunExecution: the run file only (the burst, which no bed
// needs); Analysis: analysis.yaml; Study: the plan only.
enum class Scope { Bed, Run, Execution, RunExecution, Analysis, Study };

struct Value {
  double number = 0.0;
  long long integer = 0;
  std::uint64_t unsignedInt = 0;
  std::string text;  // canonical text
};

struct KeyDef {
  std::string key;
  Type type;
  double lo, hi;
  bool loOpen, hiOpen;
  std::vector<std::string> choices;  // Type::Text
  Scope scope;
  std::string engineField;  // ParameterError::field() the engine uses for it ("" if none)
  std::string fallback;     // default, as text (for `drumseg keys`)
  std::string doc;
  std::function<void(RunSpec&, const Value&)> set;
  std::function<std::string(const RunSpec&)> get;  // canonical text of the resolved value
  bool allowsAuto = false;  // the text `auto` is a value too (integration.dt_s)
};

std::string rangeText(const KeyDef& d) {
  if (d.type == Type::Text || !d.choices.empty()) {  // an Integer with choices: its allowed values
    std::string s = "one of ";
    for (std::size_t i = 0; i < d.choices.size(); ++i) s += (i ? ", " : "") + d.choices[i];
    return s;
  }
  // A double cannot hold 2^64 - 1 (it rounds up to 2^64, which strtoull refuses): print it exactly.
  if (d.type == Type::Unsigned && d.hi >= 1.8e19) {
    std::string range(1, '[');  // appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "[" + s
    range += formatNumber(d.lo);
    range += ", ";
    range += std::to_string(std::numeric_limits<std::uint64_t>::max());
    return range + "]";
  }
  auto num = [&](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    return formatNumber(v);
  };
  return std::string(d.loOpen ? "(" : "[") + num(d.lo) + ", " + num(d.hi) + (d.hiOpen ? ")" : "]") +
         (d.allowsAuto ? " or auto" : "");
}

using Setter = std::function<void(RunSpec&, const Value&)>;
using Getter = std::function<std::string(const RunSpec&)>;

KeyDef number(std::string key, double lo, bool loOpen, double hi, bool hiOpen, Scope scope,
              std::string engineField, std::string doc, std::function<double&(RunSpec&)> ref) {
  KeyDef d{std::move(key), Type::Number, lo, hi, loOpen, hiOpen, {}, scope,
           std::move(engineField), "", std::move(doc), {}, {}};
  d.set = [ref](RunSpec& r, const Value& v) { ref(r) = v.number; };
  d.get = [ref](const RunSpec& r) { return formatNumber(ref(const_cast<RunSpec&>(r))); };
  RunSpec probe;
  d.fallback = formatNumber(ref(probe));
  return d;
}

KeyDef analysisKey(std::string name, Type type, double lo, bool loOpen, double hi, bool hiOpen,
                   std::vector<std::string> choices, std::string fallback, std::string doc) {
  KeyDef d{"analysis." + name, type, lo, hi, loOpen, hiOpen, std::move(choices), Scope::Analysis,
           "", fallback, std::move(doc), {}, {}};
  d.set = [name](RunSpec& r, const Value& v) { r.analysis[name] = v.text; };
  d.get = [name](const RunSpec& r) { return r.analysis.at(name); };
  return d;
}

const std::vector<KeyDef>& schema() {
  static const std::vector<KeyDef> keys = [] {
    std::vector<KeyDef> k;
    const Scope B = Scope::Bed, R = Scope::Run;
    k.push_back(number("drum.radius_m", 0, true, 10, false, B, "drum.radius_m",
                       "cylinder radius R (paper: 0.1)", [](RunSpec& r) -> double& { return r.sim.drum.radius_m; }));
    k.push_back(number("drum.length_m", 0, true, 10, false, B, "drum.length_m",
                       "faceplate spacing L (paper: 0.01)", [](RunSpec& r) -> double& { return r.sim.drum.length_m; }));
    k.push_back(number("drum.rpm", 0, true, 1000, false, R, "drum.rpm",
                       "simulated drum speed; or give drum.paper_rpm",
                       [](RunSpec& r) -> double& { return r.sim.drum.rpm; }));
    k.push_back(number("drum.paper_rpm", 0, true, 1000, false, R, "",
                       "speed in the reference drum; rpm = paper_rpm * sqrt(R_ref / R) with "
                       "drum.froude_reference_radius_m (same Froude number), else rpm = paper_rpm",
                       [](RunSpec& r) -> double& { return r.paperRpm; }));
    k.push_back(number("drum.froude_reference_radius_m", 0, true, 10, false, R, "",
                       "radius of the drum whose Froude numbers drum.paper_rpm reproduces (paper: 0.1)",
                       [](RunSpec& r) -> double& { return r.froudeReferenceRadius_m; }));
    k.push_back(number("beads.big.d_min_m", 1e-6, false, 0.1, false, B, "big.dMin_m",
                       "big bead diameter, lower bound (uniform)", [](RunSpec& r) -> double& { return r.sim.big.dMin_m; }));
    k.push_back(number("beads.big.d_max_m", 1e-6, false, 0.1, false, B, "big.dMax_m",
                       "big bead diameter, upper bound", [](RunSpec& r) -> double& { return r.sim.big.dMax_m; }));
    k.push_back(number("beads.small.d_min_m", 1e-6, false, 0.1, false, B, "small.dMin_m",
                       "small bead diameter, lower bound", [](RunSpec& r) -> double& { return r.sim.small.dMin_m; }));
    k.push_back(number("beads.small.d_max_m", 1e-6, false, 0.1, false, B, "small.dMax_m",
                       "small bead diameter, upper bound", [](RunSpec& r) -> double& { return r.sim.small.dMax_m; }));
    k.push_back(number("material.density_kgpm3", 1, false, 1e5, false, B, "material.density_kgpm3",
                       "bead density (solids lie between about 10 and 23000; far lighter beads have "
                       "collision periods too short for any time step)", [](RunSpec& r) -> double& { return r.sim.material.density_kgpm3; }));
    k.push_back(number("material.restitution", 0, true, 1, false, B, "material.restitution",
                       "coefficient of restitution, every pair and wall", [](RunSpec& r) -> double& { return r.sim.material.restitution; }));
    k.push_back(number("material.friction_particle", 0, false, 10, false, B, "material.muParticle",
                       "particle-particle sliding friction", [](RunSpec& r) -> double& { return r.sim.material.muParticle; }));
    k.push_back(number("material.friction_cylinder", 0, false, 10, false, B, "material.muCylinder",
                       "particle-cylinder wall sliding friction", [](RunSpec& r) -> double& { return r.sim.material.muCylinder; }));
    k.push_back(number("material.friction_faceplate", 0, false, 10, false, B, "material.muFaceplate",
                       "particle-faceplate sliding friction", [](RunSpec& r) -> double& { return r.sim.material.muFaceplate; }));
    k.push_back(number("material.rolling_friction_particle", 0, false, 10, false, B, "material.rollingParticle",
                       "particle-particle rolling friction mu_r (with contact.rolling.model): the rolling "
                       "torque is at most mu_r R* |F_n|",
                       [](RunSpec& r) -> double& { return r.sim.material.rollingParticle; }));
    k.push_back(number("material.rolling_friction_cylinder", 0, false, 10, false, B, "material.rollingCylinder",
                       "particle-cylinder rolling friction mu_r (with contact.rolling.model)",
                       [](RunSpec& r) -> double& { return r.sim.material.rollingCylinder; }));
    k.push_back(number("material.rolling_friction_faceplate", 0, false, 10, false, B, "material.rollingFaceplate",
                       "particle-faceplate rolling friction mu_r (with contact.rolling.model)",
                       [](RunSpec& r) -> double& { return r.sim.material.rollingFaceplate; }));
    k.push_back(number("contact.kn_Npm", 0, true, 1e12, false, B, "contact.kn_Npm",
                       "normal stiffness (kt follows as kt_over_kn * kn unless kt_Npm is given)",
                       [](RunSpec& r) -> double& { return r.sim.contact.kn_Npm; }));
    k.push_back(number("contact.kt_Npm", 0, false, 1e12, false, B, "contact.kt_Npm",
                       "tangential stiffness", [](RunSpec& r) -> double& { return r.sim.contact.kt_Npm; }));
    k.push_back(number("contact.collision_time_s", 0, false, 1, false, B, "contact.collisionTime_s",
                       "> 0: each pair's kn from this normal collision period", [](RunSpec& r) -> double& { return r.sim.contact.collisionTime_s; }));
    k.push_back(number("contact.kt_over_kn", 0, false, 10, false, B, "contact.ktOverKn",
                       "kt / kn", [](RunSpec& r) -> double& { return r.sim.contact.ktOverKn; }));
    {
      // The registered contact laws (engine/contact_model.h); linear is the paper's.
      KeyDef d{"contact.model", Type::Text, 0, 0, false, false, contactLawNames(), B, "contact.model", "linear",
               "contact law: linear (spring-dashpot, kn/kt or collision_time_s) or hertz_mindlin "
               "(youngs_modulus_Pa, poisson_ratio)",
               {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.sim.contact.model = v.text; };
      d.get = [](const RunSpec& r) { return r.sim.contact.model; };
      k.push_back(d);
    }
    {
      // The rolling models of the registered laws (engine/with_rolling.h); none is the paper's.
      std::vector<std::string> rolling;
      for (const auto& model : contactLawNames())
        for (const auto& name : rollingModelNames(model))
          if (std::find(rolling.begin(), rolling.end(), name) == rolling.end()) rolling.push_back(name);
      KeyDef d{"contact.rolling.model", Type::Text, 0, 0, false, false, rolling, B, "contact.rolling.model", "none",
               "rolling resistance: none (the paper's), epsd2 (elastic-plastic rolling spring, k_r = k_t R*^2, "
               "torque capped at mu_r R* |F_n|) or cdt (constant torque mu_r R* |F_n| against the rolling); "
               "mu_r from material.rolling_friction_*",
               {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.sim.contact.rolling.model = v.text; };
      d.get = [](const RunSpec& r) { return r.sim.contact.rolling.model; };
      k.push_back(d);
    }
    k.push_back(number("contact.youngs_modulus_Pa", 0, true, 1e13, false, B, "contact.youngsModulus_Pa",
                       "hertz_mindlin: Young's modulus of beads and walls",
                       [](RunSpec& r) -> double& { return r.sim.contact.youngsModulus_Pa; }));
    k.push_back(number("contact.poisson_ratio", -1, true, 0.5, true, B, "contact.poissonRatio",
                       "hertz_mindlin: Poisson ratio of beads and walls",
                       [](RunSpec& r) -> double& { return r.sim.contact.poissonRatio; }));
    k.push_back(number("integration.dt_s", 0, true, 1e-2, false, B, "integration.dt_s",
                       "time step (paper: 2e-5); auto: integration.dt_collision_fraction x the shortest "
                       "collision period of the run's beads and walls, so that the step follows a swept "
                       "stiffness (the plan prints each run's step; the ids hash the step it gives)",
                       [](RunSpec& r) -> double& { return r.sim.integration.dt_s; }));
    k.back().allowsAuto = true;
    // Up to a tenth: the engine refuses a longer step (engine/linear_law.h kTimeStepShare).
    k.push_back(number("integration.dt_collision_fraction", 0, true, 0.1, false, Scope::Study, "",
                       "with integration.dt_s: auto, the step as a share of the shortest collision period "
                       "(the paper's rule, after Ting & Corkum: a tenth; the engine allows no more)",
                       [](RunSpec& r) -> double& { return r.dtCollisionFraction; }));
    k.push_back(number("integration.gravity_mps2", 0, false, 100, false, B, "integration.gravity_mps2",
                       "gravity along -y", [](RunSpec& r) -> double& { return r.sim.integration.gravity_mps2; }));
    k.push_back(number("integration.skin_m", 0, true, 0.1, false, B, "integration.skin_m",
                       "Verlet skin of the neighbour list (> 0: with none the list is rebuilt every step)", [](RunSpec& r) -> double& { return r.sim.integration.skin_m; }));
    k.push_back(number("integration.max_overlap_fraction", 0, true, 1, false, B,
                       "integration.maxOverlapFraction", "health: overlap / smaller radius that stops a run",
                       [](RunSpec& r) -> double& { return r.sim.integration.maxOverlapFraction; }));
    {
      KeyDef d{"integration.threads", Type::Integer, 0, 1024, false, false, {}, Scope::Execution,
               "integration.threads", "0", "OpenMP threads per run, 0 = all cores (the results are the "
               "same bits for any count, so it is not part of the run's id)", {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.sim.integration.threads = static_cast<int>(v.integer); };
      d.get = [](const RunSpec& r) { return std::to_string(r.sim.integration.threads); };
      k.push_back(d);
    }
    k.push_back(number("fill.fill_fraction", 0, true, 1, true, B, "fill.fillFraction",
                       "share of the cross-section under the fill line (paper: 0.5)", [](RunSpec& r) -> double& { return r.fill.fillFraction; }));
    k.push_back(number("fill.volume_ratio", 0, true, 1000, false, B, "fill.volumeRatio",
                       "small : big solid volume (paper: 1, 1/2, 1/3); fractions like 1/3 are read exactly",
                       [](RunSpec& r) -> double& { return r.fill.volumeRatio; }));
    k.push_back(number("fill.packing_fraction", 0, true, 0.74, false, B, "fill.packingFraction",
                       "assumed bed packing used to count the beads", [](RunSpec& r) -> double& { return r.fill.packingFraction; }));
    {
      KeyDef d{"fill.seed", Type::Unsigned, 0, 1.8446744073709552e19, false, false, {}, B, "fill.seed",
               "1", "random seed of the bed (bead sizes and positions)", {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.fill.seed = v.unsignedInt; };
      d.get = [](const RunSpec& r) { return std::to_string(r.fill.seed); };
      k.push_back(d);
    }
    k.push_back(number("fill.settle_kinetic_energy_J", 0, true, 1, false, B, "fill.settleKineticEnergy_J",
                       "mean kinetic energy per bead that counts as settled", [](RunSpec& r) -> double& { return r.fill.settleKineticEnergy_J; }));
    k.push_back(number("fill.max_settle_time_s", 0, true, 1000, false, B, "fill.maxSettleTime_s",
                       "simulated time limit of each settling phase", [](RunSpec& r) -> double& { return r.fill.maxSettleTime_s; }));
    k.push_back(number("run.revolutions", 0, true, 1e4, false, R, "",
                       "revolutions simulated after settling", [](RunSpec& r) -> double& { return r.run.revolutions; }));
    {
      KeyDef d{"run.frames_per_revolution", Type::Integer, 1, 1e4, false, false, {}, R, "", "20",
               "frames written per revolution", {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.run.framesPerRevolution = static_cast<int>(v.integer); };
      d.get = [](const RunSpec& r) { return std::to_string(r.run.framesPerRevolution); };
      k.push_back(d);
    }
    k.push_back(number("run.checkpoint_every_revolutions", 0, true, 1e4, false, R, "",
                       "checkpoint cadence (rounded to whole frames)", [](RunSpec& r) -> double& { return r.run.checkpointEveryRevolutions; }));
    {
      KeyDef d{"run.burst_frames", Type::Integer, 0, 1e4, false, false, {}, Scope::RunExecution, "", "50",
               "frames of the burst after the last frame, run.burst_interval_s apart, from which free flight "
               "is measured (burst.h5; 0: none); not part of the run's id", {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.run.burstFrames = static_cast<int>(v.integer); };
      d.get = [](const RunSpec& r) { return std::to_string(r.run.burstFrames); };
      k.push_back(d);
    }
    k.push_back(number("run.burst_interval_s", 0, true, 1, false, Scope::RunExecution, "",
                       "time between burst frames (rounded to whole steps, at least one)",
                       [](RunSpec& r) -> double& { return r.run.burstInterval_s; }));
    {
      KeyDef d{"run.replicates", Type::Integer, 1, 1000, false, false, {}, Scope::Study, "", "1",
               "runs per case, each from its own bed (replicate 1 keeps fill.seed, replicate k > 1 "
               "a seed derived from fill.seed and k); cases.csv gives their mean and interval", {}, {}};
      d.set = [](RunSpec& r, const Value& v) { r.run.replicates = static_cast<int>(v.integer); };
      d.get = [](const RunSpec& r) { return std::to_string(r.run.replicates); };
      k.push_back(d);
    }
    k.push_back(analysisKey("cell_size_m", Type::Number, 0, true, 1, false, {}, "0.01",
                            "side of the square mixing-index cells (paper Fig. 4)"));
    k.push_back(analysisKey("min_occupancy", Type::Number, 0, false, 1e9, false, {}, "10",
                            "cells with fewer equivalent small particles are skipped"));
    k.push_back(analysisKey("surface_rule", Type::Text, 0, false, 0, false,
                            {"touching_front", "front_slab"}, "touching_front",
                            "surface layer: touching_front = z + r >= L/2 - surface_tolerance_m; "
                            "front_slab = z >= L/2 - surface_tolerance_m"));
    k.push_back(analysisKey("surface_tolerance_m", Type::Number, 0, false, 0.1, false, {}, "5e-05",
                            "tolerance (touching_front) or slab depth (front_slab) of the surface layer"));
    k.push_back(analysisKey("steady_state_revolutions", Type::Number, 0, true, 1e4, false, {}, "3",
                            "the last this many revolutions are averaged as the steady state"));
    k.push_back(analysisKey("grid_offsets", Type::Integer, 1, false, 16, false, {"1", "4", "16"}, "4",
                            "placements of the mixing-index grid averaged (study/analysis/mixing.h): "
                            "1 = the paper's grid only, 4 = it and the three half-cell shifts, "
                            "16 = quarter-cell shifts 4 x 4; the spread over them is reported"));
    return k;
  }();
  return keys;
}

const KeyDef* findKey(const std::string& key) {
  for (const auto& d : schema())
    if (d.key == key) return &d;
  return nullptr;
}

bool isSection(const std::string& path) {
  for (const auto& d : schema())
    if (d.key.size() > path.size() && d.key.compare(0, path.size(), path) == 0 && d.key[path.size()] == '.')
      return true;
  return false;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(const std::string& key) {
  std::string best;
  std::size_t bestD = 4;
  for (const auto& d : schema()) {
    std::size_t e = editDistance(key, d.key);
    if (e < bestD) bestD = e, best = d.key;
  }
  std::string s;
  if (!best.empty()) s = " (did you mean '" + best + "'?)";
  // The keys of the section it sits in, so the user sees what is allowed.
  std::string section = key.substr(0, key.rfind('.') == std::string::npos ? 0 : key.rfind('.'));
  if (!section.empty() && isSection(section)) {
    s += "; keys in '" + section + "':";
    for (const auto& d : schema())
      if (d.key.compare(0, section.size() + 1, section + ".") == 0) s.append(" ").append(d.key, section.size() + 1);
  }
  return s;
}

// Collects problems, in order, without repeats (a base value is checked once per run).
struct Problems {
  std::vector<std::string> lines;
  std::set<std::string> seen;
  void add(const std::string& s) {
    if (seen.insert(s).second) lines.push_back(s);
  }
  void throwIfAny() const {
    if (lines.empty()) return;
    std::string all;
    for (const auto& l : lines) all += (all.empty() ? "" : "\n") + l;
    throw StudyError(all);
  }
};

Location locOf(const YAML::Node& n, const std::string& file) { return {file, n.Mark().line + 1}; }

std::string nodeText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsMap()) return "(a mapping)";
  if (n.IsSequence()) return "(a list)";
  return "(nothing)";
}

// One scalar as written, with its place.
struct Entry {
  YAML::Node node;
  Location loc;
};
using Flat = std::map<std::string, Entry>;

struct Parsed {
  const KeyDef* def = nullptr;
  Value value;
  Location loc;
  std::string written;  // the text as written in the file
};

bool parseDouble(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* b = s.c_str();
  char* end = nullptr;
  out = std::strtod(b, &end);
  return end != b && *end == '\0' && std::isfinite(out);
}

// Reads one scalar of the key's type and range; adds a problem and returns false otherwise.
bool parseValue(const KeyDef& d, const YAML::Node& n, const Location& loc, Parsed& out, Problems& pr) {
  out.def = &d;
  out.loc = loc;
  const std::string head = loc.str() + ": key '" + d.key + "' = " + nodeText(n) + ": ";
  if (!n.IsScalar()) {
    pr.add(head + "expected a single value, allowed range " + rangeText(d));
    return false;
  }
  const std::string s = n.Scalar();
  out.written = s;
  if (d.allowsAuto && s == "auto") {  // resolved per run, from its beads (resolve)
    out.value.number = std::numeric_limits<double>::quiet_NaN();
    out.value.text = s;
    return true;
  }
  switch (d.type) {
    case Type::Number: {
      double v = 0;
      std::size_t slash = s.find('/');
      bool ok;
      if (slash != std::string::npos) {  // an exact fraction such as 1/3
        double a = 0, b = 0;
        ok = parseDouble(s.substr(0, slash), a) && parseDouble(s.substr(slash + 1), b) && b != 0;
        v = ok ? a / b : 0;
      } else {
        ok = parseDouble(s, v);
      }
      if (!ok) {
        pr.add(head + "expected a number, allowed range " + rangeText(d));
        return false;
      }
      bool inRange = (d.loOpen ? v > d.lo : v >= d.lo) && (d.hiOpen ? v < d.hi : v <= d.hi);
      if (!inRange) {
        pr.add(head + "allowed range " + rangeText(d));
        return false;
      }
      out.value.number = v;
      out.value.text = formatNumber(v);
      return true;
    }
    case Type::Integer:
    case Type::Unsigned: {
      const char* b = s.c_str();
      char* end = nullptr;
      errno = 0;
      bool ok = !s.empty();
      if (d.type == Type::Integer) {
        long long v = std::strtoll(b, &end, 10);
        ok = ok && end != b && *end == '\0' && errno == 0;
        if (ok && !d.choices.empty() &&
            std::find(d.choices.begin(), d.choices.end(), std::to_string(v)) == d.choices.end()) {
          pr.add(head + "allowed values: " + rangeText(d));
          return false;
        }
        if (ok && (v < d.lo || v > d.hi)) {
          pr.add(head + "allowed range " + rangeText(d));
          return false;
        }
        out.value.integer = v;
        out.value.text = std::to_string(v);
      } else {
        ok = ok && s[0] != '-';
        unsigned long long v = std::strtoull(b, &end, 10);
        ok = ok && end != b && *end == '\0' && errno == 0;
        out.value.unsignedInt = v;
        out.value.text = std::to_string(v);
      }
      if (!ok) {
        pr.add(head + "expected " + (d.type == Type::Integer ? "an integer" : "an unsigned integer") +
               (d.choices.empty() ? ", allowed range " : ", allowed values: ") + rangeText(d));
        return false;
      }
      return true;
    }
    case Type::Text:
      if (std::find(d.choices.begin(), d.choices.end(), s) == d.choices.end()) {
        pr.add(head + "allowed values: " + rangeText(d));
        return false;
      }
      out.value.text = s;
      return true;
  }
  return false;
}

void flattenSection(const YAML::Node& n, const std::string& prefix, const std::string& file, Flat& out,
                    Problems& pr) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string key = prefix + "." + name;
    const YAML::Node v = it->second;
    if (const KeyDef* d = findKey(key)) {
      if (v.IsNull()) {
        pr.add(locOf(it->first, file).str() + ": key '" + key + "' has no value, allowed range " + rangeText(*d));
        continue;
      }
      out[key] = Entry{v, locOf(v, file)};
    } else if (isSection(key)) {
      if (v.IsMap()) {
        flattenSection(v, key, file, out, pr);
      } else if (!v.IsNull()) {
        std::string keys;
        for (const auto& d : schema())
          if (d.key.compare(0, key.size() + 1, key + ".") == 0) keys.append(" ").append(d.key, key.size() + 1);
        pr.add(locOf(v, file).str() + ": key '" + key + "' = " + nodeText(v) + ": expected a mapping with keys:" + keys);
      }
    } else {
      pr.add(locOf(it->first, file).str() + ": unknown key '" + key + "'" + suggestion(key));
    }
  }
}

enum class FileKind { Study, Run, Bed };

// One point of a matrix axis: the keys it sets (one for a plain key's value, any number for an
// entry of `cases`, none for the base {}), and where it was written.
struct AxisPoint {
  std::vector<std::pair<std::string, Entry>> keys;
  Location loc;
};

// A matrix axis: a plain key and its values, or `cases` and its key sets.
struct MatrixAxis {
  std::string name;  // the key, or "cases"
  std::vector<AxisPoint> points;
  bool isCases() const { return name == "cases"; }
};

struct Document {
  std::string file;
  Flat flat;
  std::map<std::string, Entry> meta;  // study, description, run_id, bed_id, ...
  std::vector<MatrixAxis> matrix;
  Location matrixLoc;
};

// A walk over the mappings and lists of one file. Each is visited once: aliases can share a
// node many times over (an alias bomb) or contain themselves (&a [*a]), found by fuzz_yaml.
struct KeyWalk {
  const std::string& file;
  Problems& pr;
  std::vector<YAML::Node> seen;
};

// YAML says the keys of a mapping are unique, but yaml-cpp keeps every repeat and a lookup
// takes one of them: a repeated key or section would silently override the other.
void findRepeatedKeys(const YAML::Node& n, const std::string& prefix, KeyWalk& w) {
  if (!n.IsSequence() && !n.IsMap()) return;
  for (const YAML::Node& s : w.seen)
    if (s.is(n)) return;
  w.seen.push_back(n);
  if (n.IsSequence()) {
    for (const auto& x : n) findRepeatedKeys(x, prefix, w);
    return;
  }
  std::map<std::string, int> firstLine;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = prefix + it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    if (auto [at, fresh] = firstLine.emplace(key, line); !fresh) {
      w.pr.add(w.file + ":" + std::to_string(line) + ": key '" + key + "' repeated (first at line " +
               std::to_string(at->second) + "); each key may appear once, merge the two");
    }
    findRepeatedKeys(it->second, key + ".", w);
  }
}

// The first line that starts with ',' outside any [ ] or { } (0 if none). No study needs one,
// and yaml-cpp 0.7 never returns from such a line where a block begins (",", "- a\n,", found
// by fuzz_yaml), so it is refused before yaml-cpp sees it.
int strayCommaLine(const std::string& text) {
  int line = 1, depth = 0;
  bool lineStart = true, comment = false;
  char quote = 0, previous = '\n';  // previous: the last character that is not a blank
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      lineStart = true;
      comment = false;
      if (!quote) previous = '\n';
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (lineStart && c != ' ' && c != '\t') {
      lineStart = false;
      if (c == ',' && depth == 0) return line;
    }
    if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])))) comment = true;
    else if ((c == '"' || c == '\'') && std::strchr("\n:[{,-?", previous)) quote = c;  // it's: no quote
    else if (c == '[' || c == '{') ++depth;
    else if ((c == ']' || c == '}') && depth > 0) --depth;
    if (c != ' ' && c != '\t') previous = c;
  }
  return 0;
}

// yaml-cpp 0.7 never returns from some malformed texts (a tag before a ',', "!a,", and others
// fuzz_yaml keeps finding) and can overflow its stack on others. So the text is parsed first in
// a child process with a time limit; only a text that parses there, in time, is parsed here.
void requireYamlParserFinishes(const std::string& path, const std::string& text) {
  constexpr int kLimit_ms = 2000;  // a study file parses in milliseconds
  // A text found hanging is refused at once the next time, and one found to finish is not
  // forked for again (one file is read by several loaders; under the fuzzer's sanitizers a fork
  // costs ~20 ms, most of fuzz_yaml's time per input).
  static std::mutex hungMutex;
  static std::set<std::uint64_t> hung, finishes;
  const std::uint64_t key = fnv1a64(text);
  const std::string tooLong = path + ": YAML syntax error: the YAML parser (yaml-cpp) did not finish within " +
                              std::to_string(kLimit_ms / 1000) + " s on this file; it loops on some malformed " +
                              "YAML (a stray ',' or a tag where a value should be): check the file's syntax";
  {
    std::lock_guard<std::mutex> lock(hungMutex);
    if (hung.count(key)) throw StudyError(tooLong);
    if (finishes.count(key)) return;
  }
  const pid_t pid = ::fork();
  if (pid < 0) return;  // no child to spare: parse without the guard
  if (pid == 0) {
    try {
      YAML::LoadAll(text);
    } catch (...) {
      // A syntax error is reported by the parse in the parent.
    }
    ::_exit(0);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kLimit_ms);
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) return;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      std::lock_guard<std::mutex> lock(hungMutex);
      hung.insert(key);
      throw StudyError(tooLong);
    }
    ::usleep(1000);
  }
  if (!WIFSIGNALED(status)) {
    std::lock_guard<std::mutex> lock(hungMutex);
    finishes.insert(key);
    return;
  }
  throw StudyError(path + ": YAML syntax error: the YAML parser (yaml-cpp) crashed on this file (signal " +
                   std::to_string(WTERMSIG(status)) + "), as it does on some malformed or deeply nested YAML: " +
                   "check the file's syntax");
}

// The line of the '---' that starts the second document (a first '---' may open the first).
int secondDocumentLine(const std::string& text) {
  int line = 0, markers = 0, lastMarker = 1;
  bool contentSeen = false;
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);) {
    ++line;
    if (l.rfind("---", 0) == 0 && (l.size() == 3 || std::isspace(static_cast<unsigned char>(l[3])))) {
      lastMarker = line;
      if (++markers > 1 || contentSeen) return line;
    } else if (!l.empty() && l[0] != '#' && l.find_first_not_of(" \t\r") != std::string::npos) {
      contentSeen = true;
    }
  }
  return lastMarker;
}

YAML::Node loadYaml(const std::string& path) {
  if (!fs::exists(path)) throw StudyError(path + ": file not found");
  if (fs::is_directory(path)) throw StudyError(path + ": is a folder, expected a YAML file");
  const std::string text = readStudyFileText(path);  // a regular file of bounded size
  if (const int line = strayCommaLine(text)) {
    throw StudyError(path + ":" + std::to_string(line) + ": YAML syntax error: a line starting with ',' outside " +
                     "[ ] or { } (a list's values go inside its brackets; quote a text that starts with ',')");
  }
  if (const int line = lineNestedDeeperThan(text, kMaxYamlNesting)) {
    throw StudyError(path + ":" + std::to_string(line) + ": YAML nested too deeply: more than " +
                     std::to_string(kMaxYamlNesting) + " levels of mappings and lists (a study file nests 3)");
  }
  requireYamlParserFinishes(path, text);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw StudyError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) {
    throw StudyError(path + ":" + std::to_string(secondDocumentLine(text)) + ": a second YAML document " +
                     "('---'); a study file holds one document: merge them or split them into two files");
  }
  Problems pr;
  YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  KeyWalk walk{path, pr, {}};
  findRepeatedKeys(root, "", walk);
  pr.throwIfAny();
  return root;
}

// A key a matrix may sweep: a known run key, not a study setting. `what` names where it stands.
bool matrixKeyAllowed(const std::string& key, const Location& kl, const std::string& what, Problems& pr) {
  if (!findKey(key)) {
    pr.add(kl.str() + ": " + what + " '" + key + "': unknown key" + suggestion(key));
    return false;
  }
  if (findKey(key)->scope == Scope::Study) {
    pr.add(kl.str() + ": " + what + " '" + key + "': a study setting, not a run parameter; " +
           "set it once outside the matrix");
    return false;
  }
  return true;
}

// matrix.cases: a list of key sets, each one case point ({} = the base).
void readMatrixCases(const YAML::Node& list, const std::string& path, Document& doc, Problems& pr) {
  if (!list.IsSequence() || list.size() == 0) {
    pr.add(locOf(list, path).str() + ": matrix key 'cases' = " + nodeText(list) +
           ": expected a non-empty list of key sets, e.g. [{}, {material.friction_particle: 0.2}]");
    return;
  }
  MatrixAxis axis{"cases", {}};
  for (const auto& c : list) {
    const Location cl = locOf(c, path);
    if (!c.IsMap()) {
      pr.add(cl.str() + ": matrix key 'cases' entry = " + nodeText(c) +
             ": expected a mapping of key: value ({} for the base), e.g. {contact.kn_Npm: 800}");
      continue;
    }
    AxisPoint point{{}, cl};
    for (auto it = c.begin(); it != c.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (matrixKeyAllowed(key, locOf(it->first, path), "matrix cases key", pr))
        point.keys.emplace_back(key, Entry{it->second, locOf(it->second, path)});
    }
    axis.points.push_back(std::move(point));
  }
  doc.matrix.push_back(std::move(axis));
}

void readDocument(const std::string& path, FileKind kind, Document& doc, Problems& pr, int depth) {
  if (depth > 8) throw StudyError(path + ": 'extends' nests deeper than 8 files (a cycle?)");
  YAML::Node root = loadYaml(path);
  if (!root.IsMap()) throw StudyError(path + ":1: a study file must be a mapping of sections");
  doc.file = path;
  // `extends: other.yaml` (study files only): the other file's values, overridden here.
  if (kind == FileKind::Study && root["extends"]) {
    YAML::Node e = root["extends"];
    fs::path parent = fs::path(path).parent_path() / e.as<std::string>("");
    if (!e.IsScalar() || !fs::exists(parent)) {
      pr.add(locOf(e, path).str() + ": key 'extends' = " + nodeText(e) + ": file not found (" +
             parent.string() + ")");
    } else if (const std::string what = notARegularFile(parent.string()); !what.empty()) {
      throw StudyError(locOf(e, path).str() + ": key 'extends' = " + nodeText(e) + ": is " + what +
                       ", expected a YAML file (a regular file: a pipe or device could block or never end)");
    } else {
      readDocument(parent.string(), kind, doc, pr, depth + 1);
      doc.file = path;
    }
  }
  static const std::set<std::string> sections = {"drum", "beads", "material", "contact",
                                                 "integration", "fill", "run", "analysis"};
  std::set<std::string> metaKeys;
  if (kind == FileKind::Study) metaKeys = {"study", "description", "extends", "matrix"};
  else metaKeys = {"study", "label", "run_id", "bed_id", "engine_version", "numerics_version"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string name = it->first.Scalar();
    const YAML::Node v = it->second;
    if (sections.count(name)) {
      if (v.IsMap()) flattenSection(v, name, path, doc.flat, pr);
      else if (!v.IsNull())
        pr.add(locOf(v, path).str() + ": key '" + name + "' = " + nodeText(v) + ": expected a mapping of keys");
    } else if (name == "matrix" && metaKeys.count(name)) {
      doc.matrix.clear();  // a child's matrix replaces its parent's
      doc.matrixLoc = locOf(it->first, path);
      if (!v.IsMap()) {
        pr.add(locOf(v, path).str() + ": key 'matrix' = " + nodeText(v) +
               ": expected a mapping of key: [values]");
        continue;
      }
      for (auto m = v.begin(); m != v.end(); ++m) {
        const std::string key = m->first.Scalar();
        const Location kl = locOf(m->first, path);
        const YAML::Node list = m->second;  // m-> is a temporary: a range-for over m->second dangles
        if (key == "cases") {
          readMatrixCases(list, path, doc, pr);
          continue;
        }
        if (!matrixKeyAllowed(key, kl, "matrix key", pr)) continue;
        if (!list.IsSequence() || list.size() == 0) {
          pr.add(locOf(list, path).str() + ": matrix key '" + key + "' = " + nodeText(list) +
                 ": expected a non-empty list of values, e.g. [1, 2]");
          continue;
        }
        MatrixAxis axis{key, {}};
        for (const auto& x : list) axis.points.push_back({{{key, Entry{x, locOf(x, path)}}}, locOf(x, path)});
        doc.matrix.push_back(std::move(axis));
      }
    } else if (metaKeys.count(name)) {
      if (!v.IsScalar()) pr.add(locOf(v, path).str() + ": key '" + name + "' = " + nodeText(v) + ": expected text");
      else doc.meta[name] = Entry{v, locOf(v, path)};
    } else {
      std::string allowed;
      for (const auto& s : sections) allowed += " " + s;
      for (const auto& s : metaKeys) allowed += " " + s;
      pr.add(locOf(it->first, path).str() + ": unknown key '" + name + "'; top-level keys:" + allowed);
    }
  }
}

void initDefaults(RunSpec& r) {
  for (const auto& d : schema())
    if (d.scope == Scope::Analysis) r.analysis[d.key.substr(9)] = d.fallback;
}

// The key whose value the engine complains about, from ParameterError::field().
const KeyDef* keyForEngineField(const std::string& field) {
  for (const auto& d : schema())
    if (!d.engineField.empty() && d.engineField == field) return &d;
  auto last = [](const std::string& s) { return s.substr(s.rfind('.') == std::string::npos ? 0 : s.rfind('.') + 1); };
  const KeyDef* found = nullptr;
  for (const auto& d : schema())
    if (!d.engineField.empty() && (field.size() >= d.engineField.size() &&
                                   field.compare(field.size() - d.engineField.size(), d.engineField.size(), d.engineField) == 0)) {
      found = &d;
    }
  if (found) return found;
  int n = 0;
  for (const auto& d : schema())
    if (!d.engineField.empty() && last(d.engineField) == last(field)) found = &d, ++n;
  return n == 1 ? found : nullptr;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.') ? c : '_';
  return o;
}

std::string lastComponent(const std::string& key) { return key.substr(key.rfind('.') + 1); }

// The keys of one part of a run's parameters, as nested YAML in schema order.
enum class Part { BedId, RunId, BedFile, RunFile, Analysis };

bool inPart(Scope scope, Part part) {
  switch (part) {
    case Part::BedId: return scope == Scope::Bed;
    case Part::RunId: return scope == Scope::Bed || scope == Scope::Run;
    case Part::BedFile: return scope == Scope::Bed || scope == Scope::Execution;
    case Part::RunFile:
      return scope == Scope::Bed || scope == Scope::Run || scope == Scope::Execution || scope == Scope::RunExecution;
    case Part::Analysis: return scope == Scope::Analysis;
  }
  return false;
}

std::string body(const RunSpec& r, Part part) {
  std::ostringstream out;
  std::vector<std::string> open;  // currently open section path
  for (const auto& d : schema()) {
    const bool want = inPart(d.scope, part);
    if (!want) continue;
    if (d.key == "drum.froude_reference_radius_m" && r.froudeReferenceRadius_m <= 0) continue;
    // The linear law's runs, ids and files stay as they were before the contact model was a key.
    if (r.sim.contact.model == "linear" &&
        (d.key == "contact.model" || d.key == "contact.youngs_modulus_Pa" || d.key == "contact.poisson_ratio"))
      continue;
    // Without rolling resistance (the paper's) its keys stay out, and so every id stays.
    if (r.sim.contact.rolling.model == "none" &&
        (d.key == "contact.rolling.model" || d.key.starts_with("material.rolling_friction_")))
      continue;
    std::vector<std::string> parts;
    std::stringstream ss(d.key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << d.get(r) << "\n";
  }
  return out.str();
}

// The ids hash the numerics version (engine/numerics_version.h) and the physics keys: a release
// that keeps the bits keeps the runs, a change of the bits renames them.
std::string numericsLine() { return std::string("numerics ").append(std::to_string(kNumericsVersion)).append("\n"); }
std::string runHash(const RunSpec& r) { return hexHash(numericsLine() + body(r, Part::RunId)); }
std::string bedHash(const RunSpec& r) { return hexHash(numericsLine() + body(r, Part::BedId)); }

// integration.dt_s: auto -> a share of the shortest collision period of the run's beads and
// walls (the engine's own periods: every pair type, lightest beads, bead-wall included).
template <class At>
void resolveAutoTimeStep(RunSpec& r, const std::map<std::string, Parsed>& values, const At& at, Problems& pr) {
  const auto dt = values.find("integration.dt_s");
  r.dtAuto = dt != values.end() && dt->second.value.text == "auto";
  const char* fraction = "integration.dt_collision_fraction";
  if (values.count(fraction) && !r.dtAuto) {
    pr.add(at(fraction).str() + ": key '" + fraction + "' = " + values.at(fraction).written +
           ": applies only with integration.dt_s: auto (set that, or remove this key)");
  }
  if (!r.dtAuto) return;
  try {
    r.sim.integration.dt_s = r.dtCollisionFraction * collisionPeriodsOf(r.sim).smallest_s();
  } catch (const ParameterError&) {
    r.sim.integration.dt_s = std::numeric_limits<double>::quiet_NaN();  // validate() names the key
  }
}

// Values -> RunSpec, cross-checks and the engine's own validation; problems name file:line.
RunSpec resolve(const std::map<std::string, Parsed>& values, FileKind kind, const std::string& file,
                Problems& pr) {
  RunSpec r;
  initDefaults(r);
  r.sourceFile = file;
  for (const auto& d : schema()) {
    auto it = values.find(d.key);
    if (it == values.end()) continue;
    d.set(r, it->second.value);
    r.where[d.key] = it->second.loc;
  }
  auto at = [&](const std::string& key) {
    auto it = r.where.find(key);
    return it == r.where.end() ? Location{file, 0} : it->second;
  };
  auto has = [&](const std::string& key) { return values.count(key) > 0; };
  auto written = [&](const std::string& key) { return values.at(key).written; };
  // kt follows kn unless written (kt = kt_over_kn * kn, 2/7 by default), computed the same way
  // whether kn is written or left at its default: kn: 80 written is the same run as none.
  if (!has("contact.kt_Npm"))
    r.sim.contact.kt_Npm = r.sim.contact.ktOverKn * r.sim.contact.kn_Npm;
  for (const char* s : {"big", "small"}) {
    const SpeciesParams& sp = std::string(s) == "big" ? r.sim.big : r.sim.small;
    if (sp.dMin_m > sp.dMax_m) {
      std::string k = std::string("beads.") + s + ".d_min_m";
      pr.add(at(k).str() + ": key '" + k + "' = " + formatNumber(sp.dMin_m) + ": allowed range (0, beads." + s +
             ".d_max_m = " + formatNumber(sp.dMax_m) + "]");
    }
  }
  if (kind != FileKind::Bed) {
    // Speed: rpm, or paper_rpm (Froude-scaled when a reference radius is given).
    if (has("drum.froude_reference_radius_m") && !has("drum.paper_rpm"))
      pr.add(at("drum.froude_reference_radius_m").str() +
             ": key 'drum.froude_reference_radius_m' needs drum.paper_rpm (the speeds it scales)");
    if (has("drum.paper_rpm")) {
      double scale = r.froudeReferenceRadius_m > 0 ? std::sqrt(r.froudeReferenceRadius_m / r.sim.drum.radius_m) : 1.0;
      double rpm = r.paperRpm * scale;
      if (has("drum.rpm") && std::abs(r.sim.drum.rpm - rpm) > 1e-12 * rpm) {
        pr.add(at("drum.rpm").str() + ": key 'drum.rpm' = " + written("drum.rpm") + ": conflicts with drum.paper_rpm = " +
               written("drum.paper_rpm") + " (which gives rpm " + formatNumber(rpm) + "); set only one");
      }
      r.sim.drum.rpm = rpm;
    } else if (has("drum.rpm")) {
      r.paperRpm = r.sim.drum.rpm;
    } else {
      pr.add(file + ": no drum speed: set drum.rpm or drum.paper_rpm (in the base or the matrix)");
    }
    if (r.sim.drum.rpm > 1000)
      pr.add(at("drum.paper_rpm").str() + ": key 'drum.paper_rpm' = " + written("drum.paper_rpm") +
             ": gives rpm " + formatNumber(r.sim.drum.rpm) + ", allowed range (0, 1000]");
  } else {
    r.sim.drum.rpm = 0.0;
  }
  // The engine's own checks (time step vs collision periods, ...), mapped back to the YAML.
  auto engineCheck = [&](auto&& fn) {
    try {
      fn();
    } catch (const ParameterError& e) {
      const KeyDef* d = keyForEngineField(e.field());
      if (d) {
        std::string shown = values.count(d->key) ? values.at(d->key).written : d->get(r);
        // ParameterError::what() is "field: message"; the key already names the field.
        std::string msg = e.what();
        if (msg.compare(0, e.field().size() + 2, e.field() + ": ") == 0) msg = msg.substr(e.field().size() + 2);
        pr.add(at(d->key).str() + ": key '" + d->key + "' = " + shown + ": " + msg);
      } else {
        pr.add(file + ": " + e.what());
      }
    }
  };
  // The mixing grid's cells against the drum (study/analysis/mixing.h): caught here, before
  // the runs, rather than by the analysis after them.
  if (has("analysis.cell_size_m")) {
    const double cell = values.at("analysis.cell_size_m").value.number, D = 2.0 * r.sim.drum.radius_m;
    if (cell < D / analysis::kMaxCellsAcross || cell > D)
      pr.add(at("analysis.cell_size_m").str() + ": key 'analysis.cell_size_m' = " + written("analysis.cell_size_m") +
             ": allowed range [" + formatNumber(D / analysis::kMaxCellsAcross) + ", " + formatNumber(D) +
             "] (1 to 4096 cells across the drum's diameter)");
  }
  resolveAutoTimeStep(r, values, at, pr);
  SimParams check = r.sim;
  if (kind == FileKind::Bed) check.drum.rpm = 0.0;
  engineCheck([&] { check.validate(); });
  engineCheck([&] { r.fill.validate(); });
  // Steps, frames and beads within study/config/study_limits.h (no hang, no overflow).
  if (kind == FileKind::Bed || r.sim.drum.rpm > 0)
    for (const LimitProblem& p : runLimitProblems(r, kind == FileKind::Bed)) {
      const KeyDef* d = findKey(p.key);
      const std::string shown = values.count(p.key) ? values.at(p.key).written : d->get(r);
      pr.add(at(p.key).str() + ": key '" + p.key + "' = " + shown + ": " + p.why);
    }
  return r;
}

void parseAll(const Flat& flat, std::map<std::string, Parsed>& out, Problems& pr) {
  for (const auto& [key, e] : flat) {
    Parsed p;
    if (parseValue(*findKey(key), e.node, e.loc, p, pr)) out[key] = p;
  }
}

// A value for labels and id prefixes: numbers to 6 significant digits ("0.333333").
std::string shortValue(const Parsed& p) {
  if (p.def->type != Type::Number || p.value.text == "auto") return p.value.text;
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", p.value.number);
  return b;
}

// Replicate k > 1 of a case: its own random stream, from splitmix64 (Steele et al. 2014) of the
// base seed and k, so replicates of nearby base seeds do not share beds.
std::uint64_t replicateSeed(std::uint64_t baseSeed, int k) {
  if (k <= 1) return baseSeed;
  std::uint64_t z = baseSeed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(k);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void assignIds(RunSpec& r, const std::string& prefix, const std::string& bedPrefix) {
  r.id = (prefix.empty() ? std::string("run") : prefix) + "-" + runHash(r);
  r.bedId = (bedPrefix.empty() ? std::string("bed") : bedPrefix) + "-" + bedHash(r);
}

// The runs a study expands into (matrix points x replicates), counted before the matrix is
// expanded and its values checked: 10^6 points would take minutes and gigabytes to expand.
void requireRunCountWithinLimit(const Document& doc, const std::map<std::string, Parsed>& base) {
  const auto rep = base.find("run.replicates");
  const double replicates = rep == base.end() ? 1.0 : static_cast<double>(rep->second.value.integer);
  double runs = replicates;
  std::string product;
  for (const MatrixAxis& axis : doc.matrix) {
    runs *= static_cast<double>(axis.points.size());
    product.append(product.empty() ? "" : " x ").append(std::to_string(axis.points.size()));
  }
  if (runs <= kMaxRunsPerStudy) return;
  char n[32];
  std::snprintf(n, sizeof n, "%.6g", runs);
  throw StudyError(doc.matrixLoc.str() + ": key 'matrix' = " + (product.empty() ? "(none)" : product) +
                   " values" + (replicates > 1 ? " x " + formatNumber(replicates) + " replicates" : std::string()) +
                   " = " + n + " runs; a study may hold at most " + formatNumber(kMaxRunsPerStudy) +
                   " runs: sweep fewer values or split it into several studies");
}

struct ParsedPoint {
  std::vector<std::pair<std::string, Parsed>> keys;
  Location loc;
};

struct ParsedAxis {
  bool isCases = false;
  std::vector<std::string> keys;  // the keys its points set, in first use
  std::vector<ParsedPoint> points;
};

// A value from a file this one extends is overridden by the matrix, as any key given here
// overrides it; in the same file, base and matrix would say two things.
void requireNotInBase(const Document& doc, const std::string& key, const Location& loc, const std::string& what,
                      Problems& pr) {
  if (doc.flat.count(key) && doc.flat.at(key).loc.file == loc.file)
    pr.add(loc.str() + ": " + what + " '" + key + "' is also set in the base (" + doc.flat.at(key).loc.str() +
           "); set it in one place");
}

// One axis' values read and checked: each value in range, no value or case twice, no key set
// in two places (the base and the matrix, or a plain key and a case).
ParsedAxis parseAxis(const Document& doc, const MatrixAxis& axis, const std::map<std::string, Location>& plainKeys,
                     Problems& pr) {
  ParsedAxis out;
  out.isCases = axis.isCases();
  if (!out.isCases) requireNotInBase(doc, axis.name, axis.points.front().loc, "matrix key", pr);
  std::map<std::string, Location> seen;  // a point's canonical text -> where first
  for (const AxisPoint& point : axis.points) {
    ParsedPoint pp{{}, point.loc};
    std::vector<std::string> canonical;
    for (const auto& [key, e] : point.keys) {
      if (out.isCases) {
        if (plainKeys.count(key))
          pr.add(e.loc.str() + ": matrix cases key '" + key + "' is also a plain matrix key (" +
                 plainKeys.at(key).str() + "); sweep it in one place");
        requireNotInBase(doc, key, e.loc, "matrix cases key", pr);
      }
      Parsed p;
      if (!parseValue(*findKey(key), e.node, e.loc, p, pr)) continue;
      canonical.push_back(key + "=" + p.value.text);
      pp.keys.emplace_back(key, p);
      if (std::find(out.keys.begin(), out.keys.end(), key) == out.keys.end()) out.keys.push_back(key);
    }
    std::sort(canonical.begin(), canonical.end());  // the same set in any order
    std::string text;
    for (const std::string& c : canonical) text += c + " ";
    if (auto [first, fresh] = seen.emplace(text, point.loc); !fresh) {
      if (out.isCases)
        pr.add(point.loc.str() + ": matrix key 'cases' = {" + (text.empty() ? "" : text.substr(0, text.size() - 1)) +
               "}: the same case as at " + first->second.str() + "; list each case once");
      else if (!pp.keys.empty())
        pr.add(point.loc.str() + ": matrix key '" + axis.name + "' = " + pp.keys.front().second.written +
               ": listed twice");
    }
    out.points.push_back(std::move(pp));
  }
  return out;
}

std::vector<ParsedAxis> parseMatrix(const Document& doc, Problems& pr) {
  std::map<std::string, Location> plainKeys;
  for (const MatrixAxis& axis : doc.matrix)
    if (!axis.isCases()) plainKeys.emplace(axis.name, axis.points.front().loc);
  std::vector<ParsedAxis> out;
  for (const MatrixAxis& axis : doc.matrix) out.push_back(parseAxis(doc, axis, plainKeys, pr));
  return out;
}

}  // namespace

double RunSpec::analysisNumber(const std::string& key) const {
  auto it = analysis.find(key);
  double v = 0;
  if (it == analysis.end() || !parseDouble(it->second, v))
    throw StudyError("analysis setting '" + key + "' is missing or not a number");
  return v;
}

std::string RunSpec::analysisText(const std::string& key) const {
  auto it = analysis.find(key);
  if (it == analysis.end()) throw StudyError("analysis setting '" + key + "' is missing");
  return it->second;
}

double RunSpec::froudeNumber() const {
  const double omega = sim.drum.rpm * 2.0 * std::numbers::pi / 60.0;
  return sim.drum.radius_m * omega * omega / sim.integration.gravity_mps2;
}

std::vector<const RunSpec*> StudySpec::beds() const {
  std::vector<const RunSpec*> out;
  std::set<std::string> seen;
  for (const auto& r : runs)
    if (seen.insert(r.bedId).second) out.push_back(&r);
  return out;
}

StudySpec loadStudy(const std::string& path) {
  Problems pr;
  Document doc;
  readDocument(path, FileKind::Study, doc, pr, 0);
  StudySpec study;
  study.sourceFile = path;
  study.name = doc.meta.count("study") ? doc.meta["study"].node.Scalar() : fs::path(path).stem().string();
  if (doc.meta.count("description")) study.description = doc.meta["description"].node.Scalar();
  for (char c : study.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      pr.add(doc.meta["study"].loc.str() + ": key 'study' = " + study.name +
             ": allowed characters: letters, digits, '_', '-', '.' (it names a folder)");

  std::map<std::string, Parsed> base;
  parseAll(doc.flat, base, pr);
  requireRunCountWithinLimit(doc, base);
  const std::vector<ParsedAxis> matrix = parseMatrix(doc, pr);
  for (const ParsedAxis& axis : matrix) {
    for (const std::string& key : axis.keys)
      if (std::find(study.matrixKeys.begin(), study.matrixKeys.end(), key) == study.matrixKeys.end())
        study.matrixKeys.push_back(key);
    if (axis.isCases)
      for (const ParsedPoint& p : axis.points) {
        study.caseKeySets.emplace_back();
        for (const auto& [key, value] : p.keys) study.caseKeySets.back().push_back(key);
      }
  }
  pr.throwIfAny();

  // Cartesian product of the axes, the first varying slowest.
  std::vector<std::size_t> idx(matrix.size(), 0);
  std::map<std::string, std::string> physics;  // run hash -> the label of the first run with it
  for (bool more = true; more;) {
    std::map<std::string, Parsed> values = base;
    std::string prefix, bedPrefix, label;
    std::vector<std::string> caseKeys;
    for (std::size_t k = 0; k < matrix.size(); ++k)
      for (const auto& [key, p] : matrix[k].points[idx[k]].keys) {
        values[key] = p;
        if (matrix[k].isCases) caseKeys.push_back(key);
        // Named by the value, not by how it was written: 1/3 and 0.3333333333333333 are one run.
        const std::string shown = shortValue(p);
        std::string tag = sanitize(lastComponent(key) + shown);
        // (append() rather than + : GCC 12 warns falsely on `"x" + std::string`, bug 105329)
        prefix.append(prefix.empty() ? "" : "-").append(tag);
        if (p.def->scope == Scope::Bed) bedPrefix.append(bedPrefix.empty() ? "" : "-").append(tag);
        label.append(label.empty() ? "" : " ").append(lastComponent(key)).append("=").append(shown);
      }
    const RunSpec resolved = resolve(values, FileKind::Study, path, pr);
    std::vector<std::pair<std::string, std::string>> point;  // every matrix key, resolved
    for (const std::string& key : study.matrixKeys) point.emplace_back(key, findKey(key)->get(resolved));
    for (int k = 1; k <= resolved.run.replicates; ++k) {
      RunSpec r = resolved;
      r.study = study.name;
      r.matrixPoint = point;
      r.caseKeys = caseKeys;
      r.caseLabel = label.empty() ? "base" : label;
      r.label = r.caseLabel;
      r.replicate = k;
      std::string runPrefix = prefix, runBedPrefix = bedPrefix;
      if (r.run.replicates > 1) {
        r.fill.seed = replicateSeed(resolved.fill.seed, k);
        const std::string tag = "rep" + std::to_string(k);
        runPrefix.append(runPrefix.empty() ? "" : "-").append(tag);
        runBedPrefix.append(runBedPrefix.empty() ? "" : "-").append(tag);
        r.label.append(" replicate=").append(std::to_string(k));
      }
      assignIds(r, runPrefix, runBedPrefix);
      // Ids hash the resolved values: a case that sets a key to its base value is the base again.
      if (auto [first, fresh] = physics.emplace(runHash(r), r.label); !fresh)
        pr.add(doc.matrixLoc.str() + ": matrix gives the same run twice (" + first->second +
               (first->second == r.label ? "" : " and " + r.label) +
               "): a case that sets a key to its base value is the base; remove one");
      study.runs.push_back(std::move(r));
    }
    more = false;
    for (std::size_t k = matrix.size(); k-- > 0;) {
      if (++idx[k] < matrix[k].points.size()) {
        more = true;
        break;
      }
      idx[k] = 0;
    }
  }
  pr.throwIfAny();
  return study;
}

std::string canonicalRunText(const RunSpec& r) {
  std::ostringstream out;
  out << "# drumseg run parameters, resolved by `drumseg plan` from study '" << r.study << "'.\n"
      << "# Do not edit: `drumseg run` refuses a file that no longer matches its run_id.\n"
      << "study: " << r.study << "\n"
      << "label: \"" << r.label << "\"\n"
      << "run_id: " << r.id << "\n"
      << "bed_id: " << r.bedId << "\n"
      << "engine_version: " << engineVersion() << "\n"
      << "numerics_version: " << kNumericsVersion << "\n"
      << body(r, Part::RunFile);
  return out.str();
}

std::string canonicalBedText(const RunSpec& r) {
  std::ostringstream out;
  out << "# drumseg bed parameters, resolved by `drumseg plan` from study '" << r.study << "'.\n"
      << "# Do not edit: `drumseg bed` refuses a file that no longer matches its bed_id.\n"
      << "study: " << r.study << "\n"
      << "bed_id: " << r.bedId << "\n"
      << "engine_version: " << engineVersion() << "\n"
      << "numerics_version: " << kNumericsVersion << "\n"
      << body(r, Part::BedFile);
  return out.str();
}

std::string canonicalAnalysisText(const RunSpec& r) {
  return "# drumseg analysis settings of run " + r.id + " (written by `drumseg plan`)\n" +
         body(r, Part::Analysis);
}

namespace {
RunSpec loadResolvedFile(const std::string& path, FileKind kind) {
  Problems pr;
  Document doc;
  readDocument(path, kind, doc, pr, 0);
  std::map<std::string, Parsed> values;
  parseAll(doc.flat, values, pr);
  pr.throwIfAny();
  RunSpec r = resolve(values, kind, path, pr);
  pr.throwIfAny();
  const char* idKey = kind == FileKind::Bed ? "bed_id" : "run_id";
  if (!doc.meta.count(idKey)) throw StudyError(path + ": no " + idKey + " (not a file written by `drumseg plan`)");
  const std::string given = doc.meta[idKey].node.Scalar();
  const std::string prefix = given.substr(0, given.rfind('-') == std::string::npos ? 0 : given.rfind('-'));
  if (doc.meta.count("study")) r.study = doc.meta["study"].node.Scalar();
  if (doc.meta.count("label")) r.label = doc.meta["label"].node.Scalar();
  std::string bedGiven = doc.meta.count("bed_id") ? doc.meta["bed_id"].node.Scalar() : "";
  std::string bedPrefix = bedGiven.substr(0, bedGiven.rfind('-') == std::string::npos ? 0 : bedGiven.rfind('-'));
  assignIds(r, prefix, bedPrefix);
  const std::string expect = kind == FileKind::Bed ? r.bedId : r.id;
  if (expect != given)
    throw StudyError(doc.meta[idKey].loc.str() + ": " + idKey + " '" + given + "' does not match the parameters (" +
                     expect + ", numerics version " + std::to_string(kNumericsVersion) + "): the file was edited or "
                     "written by an engine with other numerics; run `drumseg plan` again");
  if (kind == FileKind::Run && bedGiven != r.bedId)
    throw StudyError(doc.meta["bed_id"].loc.str() + ": bed_id '" + bedGiven + "' does not match the parameters (" +
                     r.bedId + "); run `drumseg plan` again");
  // analysis.yaml beside a params.yaml, when there is one.
  if (kind == FileKind::Run) r.analysis = loadAnalysisSettings(path);
  return r;
}
}  // namespace

RunSpec loadRunFile(const std::string& paramsPath) { return loadResolvedFile(paramsPath, FileKind::Run); }
RunSpec loadBedFile(const std::string& bedYamlPath) { return loadResolvedFile(bedYamlPath, FileKind::Bed); }

std::map<std::string, std::string> loadAnalysisSettings(const std::string& runFileOrDir) {
  RunSpec defaults;
  initDefaults(defaults);
  fs::path p(runFileOrDir);
  fs::path file = fs::is_directory(p) ? p / "analysis.yaml" : p.parent_path() / "analysis.yaml";
  if (!fs::exists(file)) return defaults.analysis;
  Problems pr;
  YAML::Node root = loadYaml(file.string());
  Flat flat;
  if (root.IsMap())
    for (auto it = root.begin(); it != root.end(); ++it) {
      if (it->first.Scalar() != "analysis") {
        pr.add(locOf(it->first, file.string()).str() + ": unknown key '" + it->first.Scalar() + "'");
        continue;
      }
      if (it->second.IsMap()) flattenSection(it->second, "analysis", file.string(), flat, pr);
    }
  std::map<std::string, Parsed> values;
  parseAll(flat, values, pr);
  pr.throwIfAny();
  for (const auto& [key, p] : values) defaults.analysis[key.substr(9)] = p.value.text;
  return defaults.analysis;
}

std::vector<KeyInfo> knownKeys() {
  // The top-level keys of a study file beside its sections (readDocument).
  std::vector<KeyInfo> out = {
      {"study", "text", "letters, digits, '_', '-', '.'", "the file's name without .yaml",
       "the study's name, shown by the plan and in index.html's header (the output folder is --out, "
       "by default out/<file name>)"},
      {"description", "text", "one line", "(none)", "what the study is for: the plan and index.html's header print it"},
      {"extends", "file", "a study file, relative to this one", "(none)",
       "start from that file's values; every key given here overrides it (a chain of at most 8 files); a "
       "matrix here replaces the parent's"},
      {"matrix", "mapping", "run key: [values, ...], and cases: [{key: value, ...}, ...]", "(none: one case)",
       "the case axes: the runs are every combination of the axes (the first varying slowest) times "
       "run.replicates. A plain axis is one key and its values; `cases` is one axis whose entries are key "
       "sets, each one case point ({} = the base), so that keys set together move together (contact.kn_Npm: "
       "800 with integration.dt_s: auto) and one-at-a-time sensitivity studies are one list. Labels and ids "
       "name only the keys a point sets. A key may be set in one place only (the base, a plain axis or "
       "cases); analysis.* keys and study settings are not axes"},
  };
  const char* names[] = {"number", "integer", "unsigned integer", "text"};
  for (const auto& d : schema())
    out.push_back({d.key, names[static_cast<int>(d.type)], rangeText(d), d.fallback, d.doc});
  return out;
}

}  // namespace drumseg::study
