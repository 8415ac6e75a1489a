// drumseg submit --slurm without a cluster: script generation (task mapping, dependencies,
// throttling, paths with spaces), the queue bookkeeping against squeue output, and the
// resubmission logic with stand-in sbatch and squeue commands on PATH.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <regex>
#include <sys/wait.h>

#include "study/config/config.h"
#include "study/orchestration/plan.h"
#include "study/orchestration/run_journal.h"
#include "study/orchestration/runner.h"
#include "study/orchestration/slurm.h"
#include "study/orchestration/submit.h"
#include "study/config/usage_error.h"
#include "test_util.h"

namespace drumseg::study {
namespace {

namespace fs = std::filesystem;
namespace sl = slurm;
using testing::readText;
using testing::ScratchDir;
using testing::Shell;
using testing::shellOutput;
using testing::writeText;

int shell(const std::string& command) { return std::system(command.c_str()); }

TEST(Slurm, ShellWordsSurviveSpacesAndQuotes) {
  EXPECT_EQ(sl::shellWord("/a b/c"), "'/a b/c'");
  EXPECT_EQ(sl::shellWord("it's"), "'it'\\''s'");
  ScratchDir d("slurm_words");
  const std::string f = d.file("echo.sh");
  writeText(f, "printf '%s|' " + sl::shellWord("x 'y' $HOME \"z\"") + "\n");
  const std::string out = d.file("out.txt");
  ASSERT_EQ(shell("sh " + sl::shellWord(f) + " > " + sl::shellWord(out)), 0);
  EXPECT_EQ(readText(out), "x 'y' $HOME \"z\"|");
}

TEST(Slurm, TimeLimitsHaveTheStatedMarginAndSbatchForms) {
  EXPECT_EQ(sl::timeLimitFor(0), "0-00:15:00");           // the floor
  EXPECT_EQ(sl::timeLimitFor(3600), "0-01:40:00");        // 1.5 h + 10 min
  EXPECT_EQ(sl::timeLimitFor(2 * 86400), "3-00:10:00");   // 3 days + 10 min
  EXPECT_EQ(sl::parseTimeLimit("01:40:00"), 6000);
  EXPECT_EQ(sl::parseTimeLimit("90"), 5400);              // minutes
  EXPECT_EQ(sl::parseTimeLimit("10:30"), 630);            // MM:SS
  EXPECT_EQ(sl::parseTimeLimit("2-03"), 2 * 86400 + 3 * 3600);
  EXPECT_EQ(sl::parseTimeLimit("3-00:10:00"), sl::parseTimeLimit("72:10:00"));
  for (const char* bad : {"", "1h", "1:2:3:4", "-5", "1-", "10:", "a-01:00"}) EXPECT_EQ(sl::parseTimeLimit(bad), -1) << bad;
}

sl::ScriptPaths paths(const fs::path& root) {
  return {root / "bin dir" / "drumseg", root / "out dir", root / "my study.yaml", "ci"};
}

TEST(Slurm, SbatchArgumentsChainThrottleAndKeepPathsWhole) {
  sl::Options o;
  o.partition = "short";
  o.cpusPerTask = 4;
  o.maxParallel = 3;
  const sl::ScriptPaths p = paths("/x");
  const auto a = sl::sbatchArgs(p, o, {"runs", "afterok:41", "0-9%3", "0-01:40:00", "/x/out dir/slurm/runs.sbatch",
                                       {"/x/out dir/slurm/runs-1.txt"}});
  const std::vector<std::string> expected = {
      "--parsable", "--job-name=drumseg-ci-runs", "--chdir=/x/out dir", "--cpus-per-task=4",
      "--output=/x/out dir/slurm/logs/runs-%A_%a.out", "--partition=short", "--time=0-01:40:00", "--array=0-9%3",
      "--requeue", "--dependency=afterok:41", "--kill-on-invalid-dep=yes", "/x/out dir/slurm/runs.sbatch",
      "/x/out dir/slurm/runs-1.txt"};
  EXPECT_EQ(a, expected);
  const auto f = sl::sbatchArgs(p, o, {"figures", "", "", "", "/x/f.sbatch", {}});
  EXPECT_EQ(std::count(f.begin(), f.end(), "--requeue"), 0);
  EXPECT_EQ(f.back(), "/x/f.sbatch");
  EXPECT_EQ(f[4], "--output=/x/out dir/slurm/logs/figures-%j.out");
}

// The array script run as Slurm would: task 1 gets the index file's second line, whole, and
// the thread count as --threads and OMP_NUM_THREADS.
TEST(Slurm, ArrayTaskRunsTheRunOnItsLineOfTheIndex) {
  ScratchDir d("slurm_task");
  const sl::ScriptPaths p = paths(d.path());
  fs::create_directories(p.drumseg.parent_path());
  writeText(p.drumseg.string(), "#!/bin/sh\nprintf '%s|' \"$@\" \"OMP=$OMP_NUM_THREADS\" > \"$(dirname \"$0\")/args\"\n");
  fs::permissions(p.drumseg, fs::perms::owner_all);
  const std::string script = d.file("runs.sbatch");
  writeText(script, sl::runsScript(p, 6));
  const std::string index = d.file("runs 1.txt");
  writeText(index, "/o/runs/a/params.yaml\n/o d/runs/b c/params.yaml\n/o/runs/d/params.yaml\n");
  ASSERT_EQ(shell("SLURM_ARRAY_TASK_ID=1 bash " + sl::shellWord(script) + " " + sl::shellWord(index)), 0);
  EXPECT_EQ(readText((p.drumseg.parent_path() / "args").string()),
            "run|/o d/runs/b c/params.yaml|--threads|6|--no-progress-bar|OMP=6|");
  // A task past the end of the index is an error, not a run of nothing.
  EXPECT_NE(shell("SLURM_ARRAY_TASK_ID=3 bash " + sl::shellWord(script) + " " + sl::shellWord(index) + " 2>/dev/null"), 0);
}

// The figures job ends with the status table; an unreachable squeue (status exits 1) must not
// mark a job whose figures were made as failed, while a failed figure target still does.
TEST(Slurm, FiguresJobSucceedsWhenOnlyTheStatusTableFails) {
  ScratchDir d("slurm_figures");
  const sl::ScriptPaths p = paths(d.path());
  fs::create_directories(p.drumseg.parent_path());
  fs::create_directories(p.outDir);
  writeText(p.drumseg.string(), "#!/bin/sh\n[ \"$1\" = status ] && { echo 'Slurm not reachable' >&2; exit 1; }\nexit 0\n");
  fs::permissions(p.drumseg, fs::perms::owner_all);
  writeText((p.outDir / "study.mk").string(), "figures:\n\ttouch made\n");
  const std::string script = d.file("figures.sbatch");
  writeText(script, sl::figuresScript(p, 2));
  const std::string cd = "cd " + sl::shellWord(p.outDir.string()) + " && ";
  EXPECT_EQ(shell(cd + "bash " + sl::shellWord(script) + " 2>/dev/null"), 0);
  EXPECT_TRUE(fs::exists(p.outDir / "made"));
  writeText((p.outDir / "study.mk").string(), "figures:\n\tfalse\n");
  EXPECT_NE(shell(cd + "bash " + sl::shellWord(script) + " >/dev/null 2>&1"), 0);
}

TEST(Slurm, SqueueLinesAndPendingRangesAreRead) {
  const auto q = sl::parseSqueue("12_0 RUNNING\n12_[2-4,7%2] PENDING\n13 PENDING\n\n14_1 COMPLETED\n");
  EXPECT_EQ(q.at("12_0"), "RUNNING");
  for (const char* t : {"12_2", "12_3", "12_4", "12_7"}) EXPECT_EQ(q.at(t), "PENDING") << t;
  EXPECT_EQ(q.count("12_5"), 0u);
  EXPECT_EQ(q.at("13"), "PENDING");
  EXPECT_TRUE(sl::isActiveState("RUNNING"));
  EXPECT_TRUE(sl::isActiveState("REQUEUED"));
  EXPECT_FALSE(sl::isActiveState("COMPLETED"));
  EXPECT_FALSE(sl::isActiveState("CANCELLED"));
  EXPECT_FALSE(sl::isActiveState("TIMEOUT"));

  const std::vector<sl::LedgerEntry> ledger = {{"11", "beds", "-"}, {"12_0", "run", "a"}, {"12_1", "run", "b"},
                                               {"12_2", "run", "c"}, {"13", "figures", "-"}, {"14_1", "run", "d"}};
  const sl::ActiveJobs a = sl::activeJobs(ledger, q);
  EXPECT_EQ(a.runJob, (std::map<std::string, std::string>{{"a", "12_0"}, {"c", "12_2"}}));  // b finished, d done
  EXPECT_EQ(a.kindJob, (std::map<std::string, std::string>{{"figures", "13"}}));           // the beds job is gone
  EXPECT_EQ(a.arrayJobs, (std::set<std::string>{"12"}));
}

TEST(Slurm, FinalStatesAreReadFromSacctAndFromTheJobLog) {
  const auto f = sl::parseSacct("12_3|TIMEOUT\n12_4|CANCELLED by 0\n13|FAILED\n\n|x\n");
  EXPECT_EQ(f, (std::map<std::string, std::string>{{"12_3", "TIMEOUT"}, {"12_4", "CANCELLED"}, {"13", "FAILED"}}));
  EXPECT_EQ(sl::finalStateFromLog("slurmstepd: error: *** JOB 17 ON n1 CANCELLED AT 2026-12-22T03:00:00 DUE TO TIME "
                                  "LIMIT ***\n"),
            "TIMEOUT");
  EXPECT_EQ(sl::finalStateFromLog("slurmstepd: error: *** JOB 17 ON n1 CANCELLED AT 2026-12-22T03:00:00 ***\n"),
            "CANCELLED");
  EXPECT_EQ(sl::finalStateFromLog("slurmstepd: error: Detected 1 oom-kill event(s) in StepId=17.batch\n"),
            "OUT_OF_MEMORY");
  EXPECT_EQ(sl::finalStateFromLog("2026-12-22T03:00:00Z  run r: FAILED: particle 3 left the drum\n"), "FAILED");
  EXPECT_EQ(sl::finalStateFromLog("2026-12-22T03:00:00Z  run r: done, 31 frames in /o/runs/r/run.h5\n"), "COMPLETED");
  EXPECT_EQ(sl::finalStateFromLog("2026-12-22T03:00:00Z  run r: resuming from checkpoint\n"), "");
}

// A study folder planned for real, with stand-in sbatch / squeue that log their arguments.
class Resubmission : public ::testing::Test {
 protected:
  Resubmission() : dir_("slurm_resubmit") {
    bin_ = dir_.path() / "bin";
    out_ = dir_.path() / "out";
    fs::create_directories(bin_);
    // sbatch: log the argv, refuse --partition=nope as Slurm does, print the next job id.
    writeText((bin_ / "sbatch").string(),
              "#!/bin/sh\nfor a in \"$@\"; do case \"$a\" in --partition=nope) "
              "echo 'sbatch: error: invalid partition specified: nope' >&2; "
              "echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2; exit 1;; esac; done\n"
              "n=$(cat \"$(dirname \"$0\")/next\" 2>/dev/null || echo 100)\necho $((n + 1)) > \"$(dirname \"$0\")/next\"\n"
              "echo \"$*\" >> \"$(dirname \"$0\")/sbatch.log\"\necho \"$n\"\n");
    writeText((bin_ / "squeue").string(), "#!/bin/sh\ncat \"$(dirname \"$0\")/queue\" 2>/dev/null\n");
    writeText((bin_ / "scancel").string(), "#!/bin/sh\necho \"$*\" >> \"$(dirname \"$0\")/scancel.log\"\n");
    for (const char* t : {"sbatch", "squeue", "scancel"}) fs::permissions(bin_ / t, fs::perms::owner_all);
    study_ = (fs::path(DRUMSEG_SOURCE_DIR) / "studies" / "ci.yaml").string();
    const char* path = std::getenv("PATH");
    oldPath_ = path ? path : "";
    setenv("PATH", (bin_.string() + ":" + oldPath_).c_str(), 1);
    // A stored speed probe for every run, so that planning measures nothing.
    std::string speeds = "engine_version " + engineVersion() + "\nmeasured test\n";
    for (const auto& id : runIds()) speeds += "run_" + id + " 1e7\n";
    writeText((out_ / "engine_speed.txt").string(), speeds);
  }
  ~Resubmission() override { setenv("PATH", oldPath_.c_str(), 1); }

  int submit(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {study_, "--slurm", "--out", out_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return submitCommand(args);
  }
  std::vector<std::string> sbatchCalls() {
    std::vector<std::string> lines;
    std::ifstream in(bin_ / "sbatch.log");
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
  std::vector<std::string> runIds() {
    std::vector<std::string> ids;
    for (const auto& r : loadStudy(study_).runs) ids.push_back(r.id);
    return ids;
  }

  ScratchDir dir_;
  fs::path bin_, out_;
  std::string study_, oldPath_;
};

TEST_F(Resubmission, SubmitsOnlyWhatIsUnfinishedAndNotQueued) {
  ASSERT_EQ(submit({"--max-parallel", "2"}), 0);
  auto calls = sbatchCalls();
  ASSERT_EQ(calls.size(), 3u);
  EXPECT_NE(calls[0].find("--job-name=drumseg-ci-beds"), std::string::npos) << calls[0];
  EXPECT_NE(calls[1].find("--array=0-3%2 --requeue --dependency=afterok:100 --kill-on-invalid-dep=yes"),
            std::string::npos) << calls[1];
  EXPECT_NE(calls[2].find("--dependency=afterok:101 "), std::string::npos) << calls[2];
  const auto ids = runIds();
  EXPECT_EQ(readText((out_ / "slurm" / "runs-1.txt").string()),
            (out_ / "runs" / ids[0] / "params.yaml").string() + "\n" + (out_ / "runs" / ids[1] / "params.yaml").string() +
                "\n" + (out_ / "runs" / ids[2] / "params.yaml").string() + "\n" +
                (out_ / "runs" / ids[3] / "params.yaml").string() + "\n");

  // Beds settled, run 3 done, 0 running, 2 pending; run 1 left the queue unfinished (killed at
  // its time limit): only run 1 goes again, and the figures wait for both arrays.
  for (const auto& r : loadStudy(study_).runs) writeText(bedFilePath(out_, r.bedId).string(), "bed");
  writeText((out_ / "runs" / ids[3] / "run.h5").string(), "done");
  writeText((bin_ / "queue").string(), "101_0 RUNNING\n101_[2] PENDING\n102 PENDING\n");
  ASSERT_EQ(submit(), 0);
  calls = sbatchCalls();
  ASSERT_EQ(calls.size(), 5u);
  EXPECT_NE(calls[3].find("--array=0-0 --requeue /"), std::string::npos) << calls[3];  // no beds job to wait for
  EXPECT_NE(calls[4].find("--dependency=afterok:103:101 "), std::string::npos) << calls[4];
  EXPECT_EQ(readText((out_ / "slurm" / "runs-2.txt").string()), (out_ / "runs" / ids[1] / "params.yaml").string() + "\n");

  // Everything queued already: nothing new, and no second figures job.
  writeText((bin_ / "queue").string(), "101_0 RUNNING\n101_2 RUNNING\n103_0 RUNNING\n104 PENDING\n");
  ASSERT_EQ(submit(), 0);
  EXPECT_EQ(sbatchCalls().size(), 5u);
}

// What drumseg calibrate waits on: the jobs of the folder's ledger the queue still holds.
TEST_F(Resubmission, QueuedJobsCountTheLedgersJobsStillInTheQueue) {
  EXPECT_EQ(queuedSlurmJobs(out_), 0);  // never submitted: no ledger, nothing to wait for
  ASSERT_EQ(submit(), 0);               // beds 100, runs 101_0..3, figures 102
  writeText((bin_ / "queue").string(), "101_0 RUNNING\n101_[2-3] PENDING\n102 PENDING\n7 RUNNING\n");
  EXPECT_EQ(queuedSlurmJobs(out_), 4);  // three run tasks and the figures job; job 7 is not ours
  writeText((bin_ / "queue").string(), "101_3 COMPLETING\n");
  EXPECT_EQ(queuedSlurmJobs(out_), 1);
  writeText((bin_ / "queue").string(), "");
  EXPECT_EQ(queuedSlurmJobs(out_), 0);  // a failed run's figures job gone with it: stop waiting
  writeText((bin_ / "squeue").string(), "#!/bin/sh\necho 'slurm_load_jobs error: Unable to contact slurm controller' >&2\nexit 1\n");
  EXPECT_EQ(queuedSlurmJobs(out_), std::nullopt);
}

TEST_F(Resubmission, CompleteStudySubmitsNothing) {
  ASSERT_EQ(submit({"--dry-run"}), 0);  // plans the folder; a dry run submits nothing
  EXPECT_TRUE(sbatchCalls().empty());
  // Every target of study.mk made, in dependency order (make -q then finds nothing to do).
  for (const auto& r : loadStudy(study_).runs) writeText(bedFilePath(out_, r.bedId).string(), "bed");
  for (const auto& id : runIds()) writeText((out_ / "runs" / id / "run.h5").string(), "run");
  for (const auto& id : runIds()) writeText((out_ / "runs" / id / "analysis.h5").string(), "analysis");
  writeText((out_ / "figures" / ".done").string(), "");
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(submit(), 0);
  const std::string said = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(said.find("drumseg submit: study 'ci' is complete (4 of 4 runs done, figures up to date): nothing submitted"),
            std::string::npos) << said;
  EXPECT_TRUE(sbatchCalls().empty());
}

TEST_F(Resubmission, UnknownPartitionAndMissingSbatchAreClear) {
  try {
    submit({"--partition", "nope"});
    FAIL() << "no error";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("sbatch refused the beds job: sbatch: error: invalid partition specified: nope"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("`sinfo -s` lists them"), std::string::npos) << e.what();
  }
  setenv("PATH", dir_.file("nothing-here").c_str(), 1);
  try {
    submit();
    FAIL() << "no error";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("sbatch not found on PATH"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("make study STUDY="), std::string::npos) << e.what();
  }
}


// Issue 31: with slurmctld down, status said "no longer queued" for running and pending tasks
// (rc 0), inviting a second submit of runs still queued.
TEST_F(Resubmission, StatusWithSlurmDownSaysStatesUnknownAndFails) {
  ASSERT_EQ(submit({"--no-calibrate"}), 0);
  writeText((bin_ / "squeue").string(),
            "#!/bin/sh\necho 'slurm_load_jobs error: Unable to contact slurm controller (connect failure)' >&2\nexit 1\n");
  const Shell s = shellOutput(sl::shellWord((fs::path(DRUMSEG_BINARY_DIR) / "drumseg").string()) + " status " +
                      sl::shellWord(study_) + " --out " + sl::shellWord(out_.string()));
  EXPECT_EQ(s.rc, 1) << s.out;
  EXPECT_NE(s.out.find("drumseg status: Slurm not reachable, states unknown (squeue: slurm_load_jobs error: Unable to "
                       "contact slurm controller (connect failure))"),
            std::string::npos) << s.out;
  EXPECT_NE(s.out.find("[Slurm job 101_0, state unknown (Slurm not reachable)]"), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("queued"), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("left the queue"), std::string::npos) << s.out;
}

// A task that left the queue shows Slurm's final state: from sacct, else from its job log.
TEST_F(Resubmission, StatusShowsTheFinalStateOfTasksThatLeftTheQueue) {
  ASSERT_EQ(submit({"--no-calibrate"}), 0);  // runs are tasks 101_0 .. 101_3
  writeText((bin_ / "queue").string(), "101_0 RUNNING\n");
  writeText((bin_ / "sacct").string(), "#!/bin/sh\necho \"$*\" > \"$(dirname \"$0\")/sacct.args\"\n"
                                       "printf '101_1|TIMEOUT\\n101_2|CANCELLED by 0\\n'\n");
  fs::permissions(bin_ / "sacct", fs::perms::owner_all);
  const fs::path log = out_ / "slurm" / "logs" / "runs-101_3.out";
  writeText(log.string(), "slurmstepd: error: *** JOB 105 ON n1 CANCELLED AT 2026-12-22T03:00:00 DUE TO TIME LIMIT ***\n");
  std::vector<RunState> states = studyStatus(loadStudy(study_), out_);
  EXPECT_TRUE(addSlurmJobs(states, out_).reachable);
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[0].slurmJob, "Slurm job 101_0 RUNNING");
  EXPECT_EQ(states[1].slurmJob, "Slurm job 101_1 left the queue: TIMEOUT (sacct)");
  EXPECT_EQ(states[2].slurmJob, "Slurm job 101_2 left the queue: CANCELLED (sacct)");
  EXPECT_EQ(states[3].slurmJob, "Slurm job 101_3 left the queue: TIMEOUT (its log " + log.string() + ")");
  EXPECT_EQ(readText((bin_ / "sacct.args").string()), "-n -P -X -o JobID,State -j 101_1,101_2,101_3\n");
  // No accounting and no log line: said so, never "no longer queued".
  fs::remove(log);
  fs::remove(bin_ / "sacct");
  states = studyStatus(loadStudy(study_), out_);
  addSlurmJobs(states, out_);
  EXPECT_EQ(states[3].slurmJob,
            "Slurm job 101_3 left the queue, final state unknown (no sacct record, nothing in " + log.string() + ")");
}

// --time below the estimate warns; a run with a checkpoint is estimated for the rest only.
TEST_F(Resubmission, TimeBelowTheEstimateWarnsAndResubmitCountsTheCheckpoint) {
  ASSERT_EQ(submit({"--no-calibrate", "--dry-run"}), 0);
  const StudySpec st = loadStudy(study_);
  const RunSpec& r = st.runs[1];
  const FrameSchedule sched = frameSchedule(r);
  Checkpoint c;
  c.runId = r.id;
  c.frames = (sched.frames + 1) / 2;
  writeText((runDirectory(out_, r.id) / "checkpoint.bin").string(), encode(c));
  char percent[16];
  std::snprintf(percent, sizeof percent, "%.0f",
                100.0 * static_cast<double>(sched.stepOfFrame(c.frames - 1)) / static_cast<double>(sched.totalSteps()));
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int rc = submit({"--no-calibrate", "--dry-run", "--time", "00:00:01"});
  const std::string said = ::testing::internal::GetCapturedStdout(), warned = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(rc, 0);
  EXPECT_NE(said.find(r.id + "  " + r.label + "  "), std::string::npos) << said;
  EXPECT_NE(said.find(" (the rest after its checkpoint at " + std::string(percent) + " %)\n"), std::string::npos) << said;
  EXPECT_EQ(said.find("after its checkpoint"), said.rfind("after its checkpoint")) << said;  // only that run has one
  EXPECT_NE(warned.find("drumseg submit: warning: --time 00:00:01 is below the estimate of run "), std::string::npos)
      << warned;
  EXPECT_NE(warned.find("suggested --time 0-00:15:00"), std::string::npos) << warned;
  EXPECT_NE(said.find("--time=00:00:01"), std::string::npos) << said;  // what was asked is what is submitted
}

// `submit --no-calibrate` said "--slurm is required": options of plan are options of submit,
// and an unknown option is named as such.
// (main prints a UsageError with the usage and exits 2: tests/study/command_line_test.cpp.)
TEST_F(Resubmission, OptionsAreNamedWhenWrong) {
  auto usageErrorOf = [](const std::function<int()>& command) -> std::string {
    try {
      command();
    } catch (const UsageError& e) {
      return e.what();
    }
    return "(nothing thrown)";
  };
  EXPECT_EQ(usageErrorOf([&] { return submit({"--bogus"}); }), "unknown option '--bogus'");
  EXPECT_EQ(usageErrorOf([&] { return submitCommand({study_, "--no-calibrate"}); }),
            "--slurm is required (the only scheduler is Slurm)");
}

}  // namespace
}  // namespace drumseg::study
