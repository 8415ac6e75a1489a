#include "study/orchestration/submit.h"
#include "study/config/usage_error.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "engine/simulation.h"
#include "study/config/config.h"
#include "study/orchestration/plan.h"
#include "study/orchestration/progress.h"
#include "study/orchestration/run_journal.h"
#include "study/orchestration/runner.h"
#include "study/orchestration/slurm.h"

namespace drumseg::study {
namespace fs = std::filesystem;
namespace sl = slurm;

namespace {

struct CommandResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};

// Runs argv (looked up on PATH) without a shell and collects what it prints.
CommandResult runCommand(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  CommandResult r;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) r.output.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  if (pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == ' ')) r.output.pop_back();
  return r;
}

// squeue's list of every job and array task, one "12_3 RUNNING" line each (sl::parseSqueue).
CommandResult listQueue() { return runCommand({"squeue", "-h", "-r", "-o", "%i %T"}); }

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string dir; std::getline(ss, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::string takeOption(std::vector<std::string>& a, const std::string& flag) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] != flag) continue;
    if (i + 1 >= a.size()) throw StudyError("drumseg submit: " + flag + " needs a value");
    std::string v = a[i + 1];
    a.erase(a.begin() + static_cast<std::ptrdiff_t>(i), a.begin() + static_cast<std::ptrdiff_t>(i) + 2);
    return v;
  }
  return "";
}

bool takeFlag(std::vector<std::string>& a, const std::string& flag) {
  auto it = std::find(a.begin(), a.end(), flag);
  if (it == a.end()) return false;
  a.erase(it);
  return true;
}

int intOption(std::vector<std::string>& a, const std::string& flag, int fallback, int lo, int hi) {
  const std::string v = takeOption(a, flag);
  if (v.empty()) return fallback;
  std::size_t used = 0;
  long n = -1;
  try {
    n = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || n < lo || n > hi) {
    throw StudyError("drumseg submit: " + flag + " " + v + ": expected a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return static_cast<int>(n);
}

// Thread speed-up of one run: 1.9x on 2 threads as measured (docs/performance.md); above that,
// an assumed 90 % efficiency per doubling (not measured here: a 2-core machine).
double threadSpeedup(int threads) {
  if (threads <= 1) return 1.0;
  if (threads == 2) return 1.9;
  return 1.9 * (threads / 2.0) * std::pow(0.9, std::log2(threads / 2.0));
}

struct Plan {
  PlanResult planned;
  sl::ScriptPaths paths;
  fs::path slurmDir;
  std::vector<const RunSpec*> toSubmit;
  sl::ActiveJobs active;
  bool bedsNeeded = false;
  double longestEstimate_s = 0;
  std::string longestRun;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The part of run `r` still to run: the steps after its checkpoint over all its steps, 1
// without a usable checkpoint (a resubmitted run resumes there, so only the rest costs time).
double remainingFraction(const RunSpec& r, const fs::path& outDir) {
  const fs::path ck = runDirectory(outDir, r.id) / "checkpoint.bin";
  Checkpoint c;
  if (!fs::exists(ck) || !decode(slurp(ck), c) || c.runId != r.id || c.frames < 1) return 1.0;
  const FrameSchedule s = frameSchedule(r);
  if (c.frames >= s.frames || s.totalSteps() <= 0) return 1.0;
  return 1.0 - static_cast<double>(s.stepOfFrame(c.frames - 1)) / static_cast<double>(s.totalSteps());
}

// Prints each run's estimate on `threads` threads (the rest after its checkpoint, for a run
// that has one); returns --time for the longest.
std::string estimateTable(Plan& p, int threads, std::ostream& out) {
  out << "  estimated wall time per run on " << threads << " thread(s) (" << p.planned.cost.speedSource << ", x"
      << threadSpeedup(threads) << " for the threads):\n";
  for (const RunSpec* r : p.toSubmit) {
    const double rest = remainingFraction(*r, p.planned.outDir);
    const double s = rest * p.planned.cost.runSeconds.at(r->id) / threadSpeedup(threads);
    if (s > p.longestEstimate_s) p.longestEstimate_s = s, p.longestRun = r->id;
    char done[32];
    std::snprintf(done, sizeof done, "%.0f", 100 * (1 - rest));
    out << "    " << r->id << "  " << r->label << "  " << formatDuration(s)
        << (rest < 1 ? std::string(" (the rest after its checkpoint at ") + done + " %)" : "") << "\n";
  }
  return sl::timeLimitFor(p.longestEstimate_s);
}

// Job id from `sbatch --parsable` ("123" or "123;cluster"), or "" with the output kept in `why`.
std::string submitOne(const sl::ScriptPaths& paths, const sl::Options& o, const sl::Submission& s, std::string& why) {
  std::vector<std::string> argv = {"sbatch"};
  for (const auto& a : sl::sbatchArgs(paths, o, s)) argv.push_back(a);
  const CommandResult r = runCommand(argv);
  std::string last = r.output.substr(r.output.rfind('\n') == std::string::npos ? 0 : r.output.rfind('\n') + 1);
  last = last.substr(0, last.find(';'));
  if (r.exitCode != 0 || last.empty() || last.find_first_not_of("0123456789") != std::string::npos) {
    why = r.output.empty() ? "sbatch exited with code " + std::to_string(r.exitCode) : r.output;
    return "";
  }
  return last;
}

std::string commandText(const sl::ScriptPaths& paths, const sl::Options& o, const sl::Submission& s) {
  std::string t = "sbatch";
  for (const auto& a : sl::sbatchArgs(paths, o, s)) {
    t += ' ';
    t += sl::shellWord(a);
  }
  return t;
}

}  // namespace

int submitCommand(const std::vector<std::string>& in) {
  std::vector<std::string> a = in;
  sl::Options o;
  const bool slurm = takeFlag(a, "--slurm");
  o.dryRun = takeFlag(a, "--dry-run");
  std::string out = takeOption(a, "--out");
  o.partition = takeOption(a, "--partition");
  o.account = takeOption(a, "--account");
  o.mem = takeOption(a, "--mem");
  o.timeLimit = takeOption(a, "--time");
  o.cpusPerTask = intOption(a, "--cpus-per-task", 1, 1, 1024);
  o.maxParallel = intOption(a, "--max-parallel", 0, 0, 100000);
  const bool calibrate = takeFlag(a, "--calibrate"), noCalibrate = takeFlag(a, "--no-calibrate");
  for (const auto& x : a)
    if (x.rfind("--", 0) == 0) throw unknownOption(x);
  if (!slurm) throw UsageError("--slurm is required (the only scheduler is Slurm)");
  if (a.size() != 1) throw UsageError("one study file expected, got " + std::to_string(a.size()));
  if (calibrate && noCalibrate) throw StudyError("drumseg submit: --calibrate and --no-calibrate exclude each other");
  if (!o.timeLimit.empty() && sl::parseTimeLimit(o.timeLimit) <= 0) {
    throw StudyError("drumseg submit: --time " + o.timeLimit + ": expected HH:MM:SS, MM:SS, minutes or D-HH:MM:SS");
  }
  if (!o.dryRun && !onPath("sbatch")) {
    throw StudyError("drumseg submit: sbatch not found on PATH: install Slurm's client commands (Debian: "
                     "apt-get install slurm-client) on a machine of the cluster, or run the study here with "
                     "`make study STUDY=" + a[0] + "`");
  }
  const std::string studyPath = a[0];
  if (out.empty()) out = "out/" + fs::path(studyPath).stem().string();

  Plan p;
  PlanOptions planOptions;
  planOptions.calibrate = calibrate ? 1 : noCalibrate ? 0 : -1;  // as drumseg plan has them
  p.planned = planStudy(studyPath, out, planOptions, std::cout);
  const StudySpec& st = p.planned.study;
  const fs::path outDir = p.planned.outDir;
  p.slurmDir = outDir / "slurm";
  fs::create_directories(p.slurmDir / "logs");
  p.paths = {selfExecutable(), outDir, fs::absolute(studyPath).lexically_normal(), st.name};

  // What the queue already holds of this study.
  const std::vector<sl::LedgerEntry> ledger = sl::readLedger(p.slurmDir / "jobs.tsv");
  if (!ledger.empty() && onPath("squeue")) {
    const CommandResult q = listQueue();
    if (q.exitCode != 0) throw StudyError("drumseg submit: squeue failed, so what is queued is unknown: " + q.output);
    p.active = sl::activeJobs(ledger, sl::parseSqueue(q.output));
  }
  std::size_t done = 0;
  for (const RunSpec& r : st.runs) {
    if (fs::exists(runDirectory(outDir, r.id) / "run.h5")) ++done;
    else if (p.active.runJob.count(r.id)) std::cout << "  " << r.id << " already queued or running as job " << p.active.runJob[r.id] << "\n";
    else p.toSubmit.push_back(&r);
  }
  for (const RunSpec* r : p.toSubmit) p.bedsNeeded |= !fs::exists(bedFilePath(outDir, r->bedId));

  const bool runsActive = !p.active.arrayJobs.empty();
  if (p.toSubmit.empty() && !runsActive) {
    const CommandResult upToDate =
        runCommand({"make", "-q", "--no-print-directory", "-f", (outDir / "study.mk").string(), "figures"});
    if (upToDate.exitCode == 0) {
      std::cout << "drumseg submit: study '" << st.name << "' is complete (" << done << " of " << st.runs.size()
                << " runs done, figures up to date): nothing submitted\n";
      return 0;
    }
  }
  if (p.toSubmit.empty() && p.active.kindJob.count("figures")) {
    std::cout << "drumseg submit: nothing to submit: the figures job " << p.active.kindJob["figures"]
              << " is already queued\n";
    return 0;
  }

  // Scripts, index file, then the chain.
  const int cpus = o.cpusPerTask;
  writeIfChanged(p.slurmDir / "beds.sbatch", sl::bedsScript(p.paths, cpus));
  writeIfChanged(p.slurmDir / "runs.sbatch", sl::runsScript(p.paths, cpus));
  writeIfChanged(p.slurmDir / "figures.sbatch", sl::figuresScript(p.paths, cpus));
  const std::string estimated = p.toSubmit.empty() ? "" : estimateTable(p, cpus, std::cout);
  const std::string runTime = o.timeLimit.empty() ? estimated : o.timeLimit;
  if (!p.toSubmit.empty() && o.timeLimit.empty())
    std::cout << "  --time " << runTime << " for every task (1.5 x the longest estimate + 10 min)\n";
  if (!p.toSubmit.empty() && !o.timeLimit.empty() && sl::parseTimeLimit(o.timeLimit) < p.longestEstimate_s)
    std::cerr << "drumseg submit: warning: --time " << o.timeLimit << " is below the estimate of run " << p.longestRun
              << " (" << formatDuration(p.longestEstimate_s) << "; suggested --time " << estimated
              << "): Slurm stops such tasks at the limit, and each resumes from its last checkpoint only when "
                 "submitted again\n";
  // Submission N's index file: N counts the run arrays in the ledger (a dry run's is overwritten).
  std::set<std::string> arrays;
  for (const auto& e : ledger)
    if (e.kind == "run") arrays.insert(e.jobId.substr(0, e.jobId.find('_')));
  const std::size_t submission = arrays.size() + 1;
  const fs::path index = p.slurmDir / ("runs-" + std::to_string(submission) + ".txt");
  if (!p.toSubmit.empty()) {
    std::string lines;
    for (const RunSpec* r : p.toSubmit) lines += (runDirectory(outDir, r->id) / "params.yaml").string() + "\n";
    writeIfChanged(index, lines);
  }

  std::vector<sl::Submission> chain;
  std::string bedsDep = p.active.kindJob.count("beds") ? "afterok:" + p.active.kindJob["beds"] : "";
  if (p.bedsNeeded && bedsDep.empty()) chain.push_back({"beds", "", "", "", p.slurmDir / "beds.sbatch", {}});
  if (!p.toSubmit.empty()) {
    std::string array = "0-" + std::to_string(p.toSubmit.size() - 1);
    if (o.maxParallel > 0) array += "%" + std::to_string(o.maxParallel);
    chain.push_back({"runs", bedsDep, array, runTime, p.slurmDir / "runs.sbatch", {index.string()}});
  }
  chain.push_back({"figures", "", "", "", p.slurmDir / "figures.sbatch", {}});

  std::vector<std::string> submitted;
  std::vector<sl::LedgerEntry> entries;
  std::string previous;  // job id the next one waits for
  for (auto& s : chain) {
    if (s.kind == "runs" && !previous.empty()) s.dependency = "afterok:" + previous;
    if (s.kind == "figures") {
      std::string dep = previous;
      for (const auto& j : p.active.arrayJobs) dep += (dep.empty() ? "" : ":") + j;
      if (!dep.empty()) s.dependency = "afterok:" + dep;
    }
    if (o.dryRun) {
      std::cout << "  would submit: " << commandText(p.paths, o, s) << "\n";
      previous = "<" + s.kind + " job>";
      continue;
    }
    std::string why;
    const std::string job = submitOne(p.paths, o, s, why);
    if (job.empty()) {
      if (!submitted.empty()) {
        std::vector<std::string> cancel = {"scancel"};
        cancel.insert(cancel.end(), submitted.begin(), submitted.end());
        runCommand(cancel);
      }
      throw StudyError("drumseg submit: sbatch refused the " + s.kind + " job" +
                       (submitted.empty() ? "" : " (the jobs submitted before it were cancelled)") + ": " + why +
                       (o.partition.empty() ? "" : "\n  (partition '" + o.partition + "': `sinfo -s` lists them)"));
    }
    submitted.push_back(job);
    previous = job;
    if (s.kind == "runs") {
      for (std::size_t i = 0; i < p.toSubmit.size(); ++i)
        entries.push_back({job + "_" + std::to_string(i), "run", p.toSubmit[i]->id});
    } else {
      entries.push_back({job, s.kind, "-"});
    }
    std::cout << "  submitted " << s.kind << " job " << job
              << (s.kind == "runs" ? " (" + std::to_string(p.toSubmit.size()) + " array tasks" +
                                         (o.maxParallel > 0 ? ", at most " + std::to_string(o.maxParallel) + " at once" : "") +
                                         ", --time " + (runTime.empty() ? "none" : runTime) + ")"
                                   : "")
              << (s.dependency.empty() ? "" : ", after " + s.dependency.substr(8)) << "\n";
  }
  if (!o.dryRun) sl::appendLedger(p.slurmDir / "jobs.tsv", entries);
  std::cout << "drumseg submit: study '" << st.name << "': " << done << " runs done, "
            << p.active.runJob.size() << " already queued, " << p.toSubmit.size()
            << (o.dryRun ? " to submit (dry run: nothing submitted; scripts in " : " submitted (scripts and logs in ")
            << p.slurmDir.string() << ")\n";
  return 0;
}

namespace {

// The final states sacct gives for `jobs`; empty where sacct is missing or has no accounting.
std::map<std::string, std::string> sacctStates(const std::vector<std::string>& jobs) {
  if (jobs.empty() || !onPath("sacct")) return {};
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  const CommandResult r = runCommand({"sacct", "-n", "-P", "-X", "-o", "JobID,State", "-j", list});
  return r.exitCode == 0 ? sl::parseSacct(r.output) : std::map<std::string, std::string>{};
}

// "left the queue: TIMEOUT (sacct)", or from the job's log, or "final state unknown".
std::string leftQueueText(const std::string& job, const std::map<std::string, std::string>& finals,
                          const fs::path& outDir) {
  if (auto f = finals.find(job); f != finals.end()) return " left the queue: " + f->second + " (sacct)";
  const fs::path log = outDir / "slurm" / "logs" / ("runs-" + job + ".out");
  std::ifstream in(log, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string state = sl::finalStateFromLog(text.str());
  if (!state.empty()) return " left the queue: " + state + " (its log " + log.string() + ")";
  return " left the queue, final state unknown (no sacct record, nothing in " + log.string() + ")";
}

}  // namespace

SlurmView addSlurmJobs(std::vector<RunState>& states, const fs::path& outDir) {
  SlurmView view;
  std::map<std::string, std::string> lastJob;
  for (const auto& e : sl::readLedger(outDir / "slurm" / "jobs.tsv"))
    if (e.kind == "run") lastJob[e.runId] = e.jobId;
  if (lastJob.empty()) return view;
  auto label = [&](const std::function<std::string(const std::string& job)>& what) {
    for (auto& s : states)
      if (auto it = lastJob.find(s.id); it != lastJob.end()) s.slurmJob = "Slurm job " + it->second + what(it->second);
  };
  if (!onPath("squeue")) {
    label([](const std::string&) { return std::string(" (squeue not found)"); });
    return view;
  }
  const CommandResult q = listQueue();
  if (q.exitCode != 0) {
    view.reachable = false;
    view.why = q.output.empty() ? "squeue exited with code " + std::to_string(q.exitCode) : q.output;
    label([](const std::string&) { return std::string(", state unknown (Slurm not reachable)"); });
    return view;
  }
  const std::map<std::string, std::string> queue = sl::parseSqueue(q.output);
  std::vector<std::string> gone;
  for (const auto& s : states)  // in the table's order
    if (auto it = lastJob.find(s.id); it != lastJob.end() && !queue.count(it->second)) gone.push_back(it->second);
  const std::map<std::string, std::string> finals = sacctStates(gone);
  label([&](const std::string& job) {
    auto it = queue.find(job);
    return it != queue.end() ? " " + it->second : leftQueueText(job, finals, outDir);
  });
  return view;
}

std::optional<int> queuedSlurmJobs(const fs::path& outDir) {
  const std::vector<sl::LedgerEntry> ledger = sl::readLedger(outDir / "slurm" / "jobs.tsv");
  if (ledger.empty()) return 0;
  if (!onPath("squeue")) return std::nullopt;
  const CommandResult q = listQueue();
  if (q.exitCode != 0) return std::nullopt;
  const sl::ActiveJobs a = sl::activeJobs(ledger, sl::parseSqueue(q.output));
  return static_cast<int>(a.runJob.size() + a.kindJob.size());
}

}  // namespace drumseg::study
