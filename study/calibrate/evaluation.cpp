#include "study/calibrate/evaluation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "study/analysis/columns.h"
#include "study/analysis_steps/analyze.h"
#include "study/config/hash.h"
#include "study/orchestration/submit.h"
#include "study/storage/text_file.h"

namespace drumseg::study::calibrate {
namespace fs = std::filesystem;

namespace {

std::string g6(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Dotted keys as nested YAML sections ("material.friction_particle" -> material: {friction_particle}).
struct KeyTree {
  std::map<std::string, KeyTree> children;
  std::string value;
  void add(const std::string& key, const std::string& v) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) children[key].value = v;
    else children[key.substr(0, dot)].add(key.substr(dot + 1), v);
  }
  void write(std::string& out, int indent) const {
    for (const auto& [k, t] : children) {
      out.append(static_cast<std::size_t>(indent), ' ');
      out += k;
      out += ':';
      if (t.children.empty()) out += ' ' + t.value;
      out += '\n';
      t.write(out, indent + 2);
    }
  }
};

// The YAML body every evaluation of p shares (the part its folder's hash covers).
std::string studyBody(const CalibSpec& c, const std::vector<double>& p) {
  KeyTree keys;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) keys.add(c.parameters[i].key, g6(p[i]));
  keys.add("run.replicates", std::to_string(c.replicates));
  std::string body = "extends: " + quoted(c.basePath) + "\n";
  keys.write(body, 0);
  std::string speeds;
  for (double s : c.speeds()) speeds += std::string(speeds.empty() ? "" : ", ") + formatNumber(s);
  return body + "matrix:\n  drum.paper_rpm: [" + speeds + "]\n";
}

const analysis::SummaryColumn& column(const std::string& name) {
  for (const auto& col : analysis::summaryColumns())
    if (col.doc.name == name && col.value) return col;
  throw std::invalid_argument("no numeric summary.csv column '" + name + "'");
}

bool upToDate(const fs::path& d) {
  const std::string q = "make -q -f " + quoted((d / "study.mk").string()) + " analysis >/dev/null 2>&1";
  return std::system(q.c_str()) == 0;
}

// make -k -jN of `targets` (a study.mk target, or file paths as study.mk names them), its output
// appended to the evaluation's make.log. Failed runs are found afterwards, by their missing
// analyses.
void runMake(const fs::path& d, int jobs, const std::string& targets) {
  const std::string cmd = "make -k -j" + std::to_string(jobs) + " -f " + quoted((d / "study.mk").string()) + " " +
                          targets + " >> " + quoted((d / "make.log").string()) + " 2>&1";
  std::system(cmd.c_str());
}

bool allAccountedFor(const StudySpec& st, const fs::path& d) {
  for (const RunState& s : studyStatus(st, d))
    if (!fs::exists(d / "runs" / s.id / "analysis.h5") && s.state != "failed") return false;
  return true;
}

// The analyses of the runs that have a run.h5 and no analysis.h5, made here (each is minutes
// at most; the runs are what the cluster is for).
void analyseFinishedRuns(const StudySpec& st, const fs::path& d, int jobs) {
  const fs::path dir = fs::absolute(d).lexically_normal();  // as study.mk names its targets
  std::string targets;
  for (const RunSpec& r : st.runs)
    if (fs::exists(dir / "runs" / r.id / "run.h5") && !fs::exists(dir / "runs" / r.id / "analysis.h5"))
      targets.append(" ").append(quoted((dir / "runs" / r.id / "analysis.h5").string()));
  if (!targets.empty()) runMake(dir, jobs, targets);  // a failed analysis leaves its run out
}

// drumseg submit --slurm, then wait until every run has its analysis or failed. The analyses
// are the figures job's, which waits for every run task (afterok): a run that fails, or leaves
// the queue unfinished (time limit, cancelled), cancels it and would leave the finished runs
// unanalysed. So once the queue holds none of the evaluation's jobs, the runs that finished are
// analysed here, and the measurement takes the replicates there are. While squeue cannot be
// read the wait goes on, said once.
void runWithSlurm(const fs::path& d, const Execution& ex) {
  std::vector<std::string> args = {(d / "study.yaml").string(), "--slurm", "--out", d.string(), "--no-calibrate"};
  args.insert(args.end(), ex.submitFlags.begin(), ex.submitFlags.end());
  if (submitCommand(args) != 0) throw std::runtime_error("drumseg submit failed for " + d.string());
  const StudySpec st = loadStudy((d / "study.yaml").string());
  bool toldUnreachable = false;
  while (!allAccountedFor(st, d)) {
    const std::optional<int> queued = queuedSlurmJobs(d);
    if (queued == 0) {
      analyseFinishedRuns(st, d, ex.jobs);
      return;
    }
    if (!queued && !toldUnreachable) {
      std::cerr << "drumseg calibrate: squeue cannot be read; waiting for " << d.string() << "'s runs\n";
      toldUnreachable = true;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(ex.pollSeconds));
  }
}

Measurement measure(const StudySpec& st, const fs::path& d, const Target& t, std::vector<std::string>& missing) {
  const auto& col = column(t.observable);
  std::vector<double> v;
  for (const RunSpec& r : st.runs) {
    if (std::abs(r.paperRpm - t.paperRpm) > 1e-9 * t.paperRpm) continue;
    const fs::path a = d / "runs" / r.id / "analysis.h5";
    if (!fs::exists(a)) {
      missing.push_back(r.id);
      continue;
    }
    const double x = col.value(readRunAnalysis(a).summary);
    if (std::isfinite(x)) v.push_back(x);
  }
  Measurement m;
  m.n = static_cast<int>(v.size());
  if (m.n < 2) return m;
  for (double x : v) m.mean += x / m.n;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / (m.n - 1) / m.n);
  return m;
}

}  // namespace

std::string parameterText(const CalibSpec& c, const std::vector<double>& p) {
  std::string s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i) s += ' ';
    s += c.parameters[i].shortName();
    s += '=';
    s += g6(p[i]);
  }
  return s;
}

std::vector<double> roundedParameters(const CalibSpec& c, const std::vector<double>& p) {
  std::vector<double> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& q = c.parameters[i];
    const double step = (q.max - q.min) * 1e-4;
    const double v = std::min(q.max, std::max(q.min, q.min + std::round((p[i] - q.min) / step) * step));
    r[i] = std::stod(g6(v));
  }
  return r;
}

std::string evaluationHash(const CalibSpec& c, const std::vector<double>& p) { return hexHash(studyBody(c, p), 12); }

std::string evaluationStudyText(const CalibSpec& c, const std::vector<double>& p) {
  // No calibration name here: two calibrations of the same base, parameters, replicates and speeds
  // share their evaluations (copy one's evals/ folder into the other's output folder).
  return "# A drumseg calibrate evaluation (written by drumseg; its folder is the hash of the lines below)\n"
         "study: eval-" + evaluationHash(c, p) + "\ndescription: \"calibration evaluation at " + parameterText(c, p) +
         "\"\n" + studyBody(c, p);
}

PlanResult planEvaluation(const CalibSpec& c, const std::vector<double>& p, const fs::path& dir, int jobs, int probe,
                          std::ostream& console) {
  const fs::path d = dir / "evals" / evaluationHash(c, p);
  writeIfChanged(d / "study.yaml", evaluationStudyText(c, p));
  PlanOptions o;
  o.calibrate = probe;
  o.jobs = jobs;
  return planStudy((d / "study.yaml").string(), d, o, console);
}

void checkBoundsWithStudy(const CalibSpec& c, const fs::path& dir) {
  loadStudy(c.basePath);  // its own file:line errors
  std::vector<double> start;
  for (const auto& q : c.parameters) start.push_back(q.start);
  std::string problems;
  for (std::size_t i = 0; i < c.parameters.size(); ++i)
    for (double bound : {c.parameters[i].min, c.parameters[i].max}) {
      std::vector<double> p = start;
      p[i] = bound;
      const fs::path f = dir / "evals" / "bounds_check.yaml";
      writeTextAtomic(f, evaluationStudyText(c, roundedParameters(c, p)));
      try {
        loadStudy(f.string());
      } catch (const StudyError& e) {
        problems += std::string(problems.empty() ? "" : "\n") + c.parameters[i].where.str() + ": parameter '" +
                    c.parameters[i].key + "' = " + formatNumber(bound) + " (a bound): the study refuses it:\n  " + e.what();
      }
      fs::remove(f);
    }
  if (!problems.empty()) throw StudyError(problems);
}

Evaluation evaluate(const CalibSpec& c, const std::vector<double>& pIn, const fs::path& dir, const Execution& ex) {
  Evaluation e;
  e.p = roundedParameters(c, pIn);
  e.hash = evaluationHash(c, e.p);
  const fs::path d = dir / "evals" / e.hash;
  const auto t0 = std::chrono::steady_clock::now();  // planning included: the ETA's unit
  std::ostringstream planLog;
  planEvaluation(c, e.p, dir, ex.jobs, 0, planLog);
  writeTextAtomic(d / "plan.log", planLog.str());
  const fs::path wallFile = d / "wall_s.txt";
  e.reused = fs::exists(wallFile) && upToDate(d);
  if (!e.reused) {
    if (ex.slurm) runWithSlurm(d, ex);
    else runMake(d, ex.jobs, "analysis");
  }
  const StudySpec st = loadStudy((d / "study.yaml").string());
  std::vector<std::string> missing;
  for (const Target& t : c.targets) {
    e.targets.push_back(measure(st, d, t, missing));
    if (e.targets.back().n < 2)
      throw std::runtime_error("evaluation " + d.string() + " (" + parameterText(c, e.p) + "): " +
                               std::to_string(e.targets.back().n) + " replicate(s) of " + t.observable +
                               " at paper_rpm " + formatNumber(t.paperRpm) +
                               " finished, 2 needed (see its make.log and each run's log.txt)");
  }
  if (e.reused) {
    std::ifstream(wallFile) >> e.wall_s;
  } else {
    e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeTextAtomic(wallFile, formatNumber(e.wall_s) + "\n");
  }
  return e;
}

}  // namespace drumseg::study::calibrate
