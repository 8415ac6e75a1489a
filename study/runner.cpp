#include "study/runner.h"

#include "study/text_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "study/hash.h"
#include "study/progress.h"
#include "study/run_file.h"
#include "study/stop_signal.h"

namespace drumseg::study {
namespace fs = std::filesystem;

namespace {

std::string toHex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::uint64_t fnvBytes(const std::uint8_t* p, std::size_t n) {
  return fnv1a64(std::string_view(reinterpret_cast<const char*>(p), n));
}

void atomicWrite(const fs::path& path, const std::string& bytes) { writeTextAtomic(path, bytes); }

std::string readAll(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw fileError("read", path, errno);
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int err = errno;
      ::close(fd);
      throw fileError("read", path, err);
    }
    if (r == 0) break;
    out.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fd);
  return out;
}

// Removes `path` if it is there; a failure other than "not there" names the path and why.
void removeFile(const fs::path& path) {
  std::error_code ec;
  fs::remove(path, ec);
  if (ec) throw fileError("remove", path, ec.value());
}

std::string hostName() {
  char h[256] = "";
  ::gethostname(h, sizeof h - 1);
  return h;
}

// Appends to log.txt and echoes to the console.
class RunLog {
 public:
  RunLog(const fs::path& path, std::ostream& console) : console_(console) {
    // Opened once with open(2) for its errno: an ofstream that cannot open says nothing.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) throw fileError("append to", path, errno);
    ::close(fd);
    out_.open(path, std::ios::app);
  }
  void line(const std::string& s) {
    const std::string l = utcNow() + "  " + s + "\n";
    out_ << l << std::flush;
    console_ << l << std::flush;
  }
  std::ostream& file() { return out_; }

 private:
  std::ofstream out_;
  std::ostream& console_;
};

// Frames journal: fixed-size records appended as the run goes.
struct JournalHeader {
  std::int64_t step;
  double time_s, drumAngle_rad, revolutions, kineticEnergy_J, potentialEnergy_J;
};
std::size_t recordBytes(std::size_t n) { return sizeof(JournalHeader) + 9 * n * sizeof(float); }

// Checkpoint: engine state + how many frames the journal held then + provenance to carry over.
struct Checkpoint {
  std::string runId;
  std::int64_t frames = 0;     // frames in the journal at the checkpoint
  std::int64_t bedSteps = 0;   // engine step count of the bed (run steps count from there)
  std::string startTime, resumed;
  std::vector<std::uint8_t> state;
};

void putU64(std::string& s, std::uint64_t v) { s.append(reinterpret_cast<const char*>(&v), 8); }
void putStr(std::string& s, const std::string& t) {
  putU64(s, t.size());
  s += t;
}

std::string encode(const Checkpoint& c) {
  std::string s = "DRUMSEGCKPT1";
  putStr(s, c.runId);
  putU64(s, static_cast<std::uint64_t>(c.frames));
  putU64(s, static_cast<std::uint64_t>(c.bedSteps));
  putStr(s, c.startTime);
  putStr(s, c.resumed);
  putStr(s, std::string(c.state.begin(), c.state.end()));
  putU64(s, fnv1a64(s));
  return s;
}

bool decode(const std::string& s, Checkpoint& c) {
  if (s.size() < 20 || s.compare(0, 12, "DRUMSEGCKPT1") != 0) return false;
  std::uint64_t sum;
  std::memcpy(&sum, s.data() + s.size() - 8, 8);
  if (sum != fnv1a64(std::string_view(s.data(), s.size() - 8))) return false;
  std::size_t pos = 12;
  auto u64 = [&](std::uint64_t& v) {
    if (pos + 8 > s.size() - 8) return false;
    std::memcpy(&v, s.data() + pos, 8);
    pos += 8;
    return true;
  };
  auto str = [&](std::string& t) {
    std::uint64_t n;
    if (!u64(n) || n > s.size() - 8 - pos) return false;  // not pos + n: that can wrap
    t.assign(s.data() + pos, n);
    pos += n;
    return true;
  };
  std::uint64_t frames, bedSteps;
  std::string state;
  if (!str(c.runId) || !u64(frames) || !u64(bedSteps) || !str(c.startTime) || !str(c.resumed) || !str(state))
    return false;
  c.frames = static_cast<std::int64_t>(frames);
  c.bedSteps = static_cast<std::int64_t>(bedSteps);
  c.state.assign(state.begin(), state.end());
  return true;
}

// The message comes second: a failure recorded in place on a full disk may be cut short.
std::string statusText(const std::string& state, std::int64_t frame, std::int64_t frames, double fraction,
                       double eta_s, double rate, std::string message) {
  for (char& c : message)
    if (c == '\n') c = ' ';
  std::ostringstream s;
  s << "state " << state << "\nmessage " << message << "\nframe " << frame << "\nframes " << frames << "\nfraction "
    << fraction << "\neta_s " << eta_s << "\nparticle_steps_per_s " << rate << "\npid " << ::getpid() << "\nupdated "
    << std::time(nullptr) << "\n";
  return s.str();
}

void writeStatus(const fs::path& dir, const std::string& state, std::int64_t frame, std::int64_t frames,
                 double fraction, double eta_s, double rate, const std::string& message) {
  atomicWrite(dir / "status", statusText(state, frame, frames, fraction, eta_s, rate, message));
}

// The status of a failed run: atomically, or, where that cannot be (a full disk), the existing
// status file rewritten in place. Returns why neither worked, or "".
std::string recordFailedStatus(const fs::path& dir, const std::string& text) {
  std::string why;
  try {
    atomicWrite(dir / "status", text);
    return "";
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::error_code ec;
  if (!fs::exists(dir / "status", ec)) return why;
  try {
    overwriteInPlace(dir / "status", text);
    return "";
  } catch (const std::exception& e) {
    return why + "; " + e.what();
  }
}

// What atomicWrite leaves when a process dies between its open and its rename.
void removeStaleTmpFiles(const fs::path& dir) {
  for (const char* f : {"failed.tmp", "status.tmp", "checkpoint.bin.tmp", "run.h5.tmp"}) removeFile(dir / f);
}

RunSpec withThreads(RunSpec r, int threads) {
  if (threads > 0) r.sim.integration.threads = threads;
  return r;
}

SimParams bedParams(const RunSpec& r) {
  SimParams p = r.sim;
  p.drum.rpm = 0.0;  // beds settle at rest; runs restore them into these params, then setRpm
  return p;
}

}  // namespace

std::string utcNow() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::int64_t FrameSchedule::stepOfFrame(std::int64_t k) const {
  return std::min<std::int64_t>(std::llround(static_cast<double>(k) * stepsPerFrame), endStep);
}

std::string FrameSchedule::describe() const { return describeFrames() + ", " + std::to_string(totalSteps()) + " steps"; }

std::string FrameSchedule::describeFrames() const {
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  std::string s = g(static_cast<double>(endStep) / stepsPerRevolution) + " revolutions, " + std::to_string(frames) +
                  " frames (every " + g(1.0 / framesPerRevolution) + " revolution";
  if (partialLastFrame)
    s += ", the last " + g(static_cast<double>(endStep - stepOfFrame(frames - 2)) / stepsPerRevolution) +
         " after the one before";
  return s + ")";
}

FrameSchedule frameSchedule(const RunSpec& r) {
  FrameSchedule s;
  // One revolution takes 60 / rpm seconds.
  s.stepsPerRevolution = 60.0 / (r.sim.drum.rpm * r.sim.integration.dt_s);
  s.framesPerRevolution = r.run.framesPerRevolution;
  s.stepsPerFrame = s.stepsPerRevolution / r.run.framesPerRevolution;
  // Whole frame intervals; a product meant whole (0.3 x 20 = 6.000000000000001) counts as whole.
  const double intervals = r.run.revolutions * r.run.framesPerRevolution;
  const auto whole = static_cast<std::int64_t>(std::floor(intervals + 1e-9 * std::max(1.0, intervals)));
  s.endStep = std::llround(r.run.revolutions * s.stepsPerRevolution);
  s.frames = whole + 1;
  // The rest of the revolutions asked, if it is a step or more: one shorter frame at the end.
  if (s.endStep > std::llround(static_cast<double>(whole) * s.stepsPerFrame)) {
    ++s.frames;
    s.partialLastFrame = true;
  }
  s.checkpointEvery = std::max<std::int64_t>(1, std::llround(r.run.checkpointEveryRevolutions * r.run.framesPerRevolution));
  return s;
}

void writeBedFile(const std::string& path, const BedFile& bed) {
  std::ostringstream h;
  h.precision(17);
  h << "drumseg-bed 1\nbed_id " << bed.bedId << "\nengine_version " << bed.engineVersion << "\nn_big "
    << bed.report.nBig << "\nn_small " << bed.report.nSmall << "\nfill_fraction " << bed.report.fillFraction
    << "\npacking_fraction " << bed.report.packingFraction << "\nsettle_time_s " << bed.report.settleTime_s
    << "\nfinal_kinetic_energy_J " << bed.report.finalKineticEnergy_J << "\nsteps " << bed.steps
    << "\nstate_bytes " << bed.state.size() << "\nstate_fnv1a " << toHex(fnvBytes(bed.state.data(), bed.state.size()))
    << "\nend\n";
  std::string all = h.str();
  all.append(reinterpret_cast<const char*>(bed.state.data()), bed.state.size());
  atomicWrite(path, all);
}

BedFile readBedFile(const std::string& path) {
  const std::string all = readAll(path);
  std::size_t end = all.find("\nend\n");
  if (all.compare(0, 14, "drumseg-bed 1\n") != 0 || end == std::string::npos)
    throw std::runtime_error(path + ": not a drumseg bed file");
  BedFile b;
  std::istringstream h(all.substr(0, end + 1));
  std::string key, sumHex;
  std::size_t bytes = 0;
  while (h >> key) {
    if (key == "bed_id") h >> b.bedId;
    else if (key == "engine_version") h >> b.engineVersion;
    else if (key == "n_big") h >> b.report.nBig;
    else if (key == "n_small") h >> b.report.nSmall;
    else if (key == "fill_fraction") h >> b.report.fillFraction;
    else if (key == "packing_fraction") h >> b.report.packingFraction;
    else if (key == "settle_time_s") h >> b.report.settleTime_s;
    else if (key == "final_kinetic_energy_J") h >> b.report.finalKineticEnergy_J;
    else if (key == "steps") h >> b.steps;
    else if (key == "state_bytes") h >> bytes;
    else if (key == "state_fnv1a") h >> sumHex;
    else h.ignore(1 << 20, '\n');
  }
  const std::size_t start = end + 5;
  if (all.size() - start != bytes) throw std::runtime_error(path + ": truncated bed file");
  b.state.assign(all.begin() + static_cast<std::ptrdiff_t>(start), all.end());
  if (toHex(fnvBytes(b.state.data(), b.state.size())) != sumHex)
    throw std::runtime_error(path + ": bed file checksum mismatch (corrupt)");
  return b;
}

fs::path runDirectory(const fs::path& outDir, const std::string& runId) { return outDir / "runs" / runId; }
fs::path bedFilePath(const fs::path& outDir, const std::string& bedId) { return outDir / "beds" / (bedId + ".bed"); }

fs::path makeBed(const std::string& bedYamlPath, std::ostream& console) {
  RunSpec spec = loadBedFile(bedYamlPath);
  const fs::path bedPath = fs::path(bedYamlPath).replace_extension(".bed");
  RunLog log(fs::path(bedYamlPath).replace_extension(".log"), console);
  if (fs::exists(bedPath)) {
    log.line("bed " + spec.bedId + ": already settled (" + bedPath.string() + ")");
    return bedPath;
  }
  const auto [nBig, nSmall] = beadCounts(spec.sim, spec.fill);
  log.line("bed " + spec.bedId + ": filling " + std::to_string(nBig) + " big + " + std::to_string(nSmall) +
           " small beads, volume ratio " + formatNumber(spec.fill.volumeRatio) + ", seed " +
           std::to_string(spec.fill.seed));
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(bedParams(spec));
  FillReport rep = fillDrum(sim, spec.fill, [&](const std::string& s) { log.line("bed " + spec.bedId + ": " + s); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BedFile bed{spec.bedId, engineVersion(), rep, sim.stepCount(), sim.checkpoint()};
  writeBedFile(bedPath.string(), bed);
  std::ostringstream s;
  s << "bed " << spec.bedId << ": settled " << rep.nBig << " big + " << rep.nSmall << " small in "
    << rep.settleTime_s << " s simulated (" << sim.stepCount() << " steps, " << wall << " s wall); fill fraction "
    << rep.fillFraction << " (asked " << spec.fill.fillFraction << "), packing fraction " << rep.packingFraction
    << ", final kinetic energy " << rep.finalKineticEnergy_J << " J per bead";
  log.line(s.str());
  return bedPath;
}

RunOutcome executeRun(const std::string& paramsPath, const RunOptions& options, std::ostream& console) {
  const RunSpec spec = withThreads(loadRunFile(paramsPath), options.threads);
  const fs::path dir = fs::path(paramsPath).parent_path();
  const fs::path outDir = dir.parent_path().parent_path();
  const fs::path h5Path = dir / "run.h5", journalPath = dir / "frames.journal", ckptPath = dir / "checkpoint.bin";
  RunLog log(dir / "log.txt", console);
  removeStaleTmpFiles(dir);
  if (fs::exists(h5Path)) {
    // Same id, so the same trajectory: only a label or the study name changed. Mark run.h5
    // current so make does not ask again.
    fs::last_write_time(h5Path, fs::file_time_type::clock::now());
    log.line("run " + spec.id + ": already complete (" + h5Path.string() + ")");
    return RunOutcome::Done;
  }
  removeFile(dir / "failed");
  const FrameSchedule sched = frameSchedule(spec);
  std::int64_t frame = 0;  // next frame to write
  // The reason goes to the console and the log first, then to `failed` (small, tried first)
  // and the status; on a full disk, where neither can be made anew, the status file is
  // rewritten in place, and `drumseg status` reads the failure from it.
  auto fail = [&](const std::string& why) {
    log.line("run " + spec.id + ": FAILED: " + why);
    std::string markerError;
    try {
      atomicWrite(dir / "failed", why + "\n");
    } catch (const std::exception& e) {
      markerError = e.what();
    }
    const std::string statusError = recordFailedStatus(dir, statusText("failed", frame, sched.frames, 0, 0, 0, why));
    if (!markerError.empty() && !statusError.empty())
      log.line("run " + spec.id + ": the failure could not be recorded in " + dir.string() + " (" + markerError +
               "; " + statusError + "); its reason is the FAILED line above");
    return RunOutcome::Failed;
  };
  try {
    const fs::path bedPath = bedFilePath(outDir, spec.bedId);
    if (!fs::exists(bedPath)) return fail("bed " + bedPath.string() + " does not exist (make it first: drumseg bed)");
    const BedFile bed = readBedFile(bedPath.string());
    if (bed.bedId != spec.bedId) return fail(bedPath.string() + " holds bed " + bed.bedId + ", not " + spec.bedId);

    Simulation sim(bedParams(spec));
    Checkpoint ck;
    ck.runId = spec.id;
    bool resumed = false;
    if (fs::exists(ckptPath)) {
      Checkpoint c;
      // Frames within the schedule before the journal's size is asked for them (a damaged
      // count would overflow frames * record bytes).
      if (decode(readAll(ckptPath), c) && c.runId == spec.id && c.frames >= 1 && c.frames < sched.frames &&
          fs::exists(journalPath) &&
          fs::file_size(journalPath) >= static_cast<std::uintmax_t>(c.frames) * recordBytes(bed.report.nBig + bed.report.nSmall)) {
        try {
          sim.restore(c.state);
          ck = c;
          frame = ck.frames;
          resumed = true;
        } catch (const std::exception& e) {
          // E.g. a checkpoint of an engine build whose state layout differs.
          log.line("run " + spec.id + ": checkpoint " + ckptPath.string() + " does not restore (" + e.what() +
                   "); starting again from the bed");
          sim = Simulation(bedParams(spec));
        }
      }
      if (resumed) {
        const double rev = static_cast<double>(frame - 1) / spec.run.framesPerRevolution;
        ck.resumed += (ck.resumed.empty() ? "" : "; ") + utcNow() + " from checkpoint at frame " +
                      std::to_string(frame - 1) + " (revolution " + formatNumber(rev) + ") on " + hostName();
        log.line("run " + spec.id + ": resuming from checkpoint " + ckptPath.string() + " at frame " +
                 std::to_string(frame - 1) + " of " + std::to_string(sched.frames - 1) + " (revolution " +
                 formatNumber(rev) + ", run step " + std::to_string(sim.stepCount() - ck.bedSteps) + ")");
      } else {
        log.line("run " + spec.id + ": checkpoint " + ckptPath.string() +
                 " is unusable (corrupt or its frames are missing); starting again from the bed");
      }
    }
    if (!resumed) {
      sim.restore(bed.state);
      ck.bedSteps = sim.stepCount();
      ck.startTime = utcNow();
      if (fs::exists(journalPath) || fs::exists(ckptPath))
        ck.resumed = utcNow() + " restarted from the bed (no usable checkpoint)";
      log.line("run " + spec.id + " (" + spec.label + "): " + std::to_string(sim.particleCount()) + " beads, " +
               formatNumber(spec.sim.drum.rpm) + " rpm (paper " + formatNumber(spec.paperRpm) + " rpm, Fr " +
               formatNumber(spec.froudeNumber()) + "), " + sched.describe() + " of " +
               formatNumber(spec.sim.integration.dt_s) + " s");
    }
    sim.setRpm(spec.sim.drum.rpm);
    const std::size_t n = sim.particleCount();
    const std::size_t rec = recordBytes(n);
    // Cut the journal back to the checkpoint's frames (a kill may have left more, or half a one).
    if (!resumed) removeFile(journalPath);
    const bool journalThere = fs::exists(journalPath);
    int jfd = ::open(journalPath.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (jfd < 0) return fail(fileError(journalThere ? "open" : "create", journalPath, errno).what());
    struct Closer {
      int fd;
      ~Closer() { ::close(fd); }
    } closer{jfd};
    if (::ftruncate(jfd, static_cast<off_t>(frame) * static_cast<off_t>(rec)) != 0)
      return fail(fileError("cut back", journalPath, errno).what());

    const double dt = spec.sim.integration.dt_s;
    const double revPerStep = dt * spec.sim.drum.rpm / 60.0;
    const double angle0 = 0.0;  // the bed settles at rest with the drum at angle 0
    FrameState state;
    std::string buf(rec, '\0');
    auto appendFrame = [&](std::int64_t runStep) {
      sim.copyState(state);
      JournalHeader jh{runStep, static_cast<double>(runStep) * dt, sim.drumAngle_rad() - angle0,
                       static_cast<double>(runStep) * revPerStep, sim.kineticEnergy_J(), sim.potentialEnergy_J()};
      std::memcpy(buf.data(), &jh, sizeof jh);
      float* f = reinterpret_cast<float*>(buf.data() + sizeof jh);
      const std::vector<Eigen::Vector3d>* arrays[3] = {&state.position, &state.velocity, &state.angularVelocity};
      for (int a = 0; a < 3; ++a)
        for (std::size_t i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c) *f++ = static_cast<float>((*arrays[a])[i][c]);
      appendAll(jfd, buf.data(), rec, journalPath);
    };

    Progress progress(static_cast<double>(n), sched.totalSteps(), dt, spec.sim.drum.rpm, options.progressBar,
                      options.plainLineInterval_s, log.file(), console);
    const std::int64_t firstFrame = frame;
    if (frame == 0) {
      appendFrame(0);
      frame = 1;
    }
    progress.update(sched.stepOfFrame(frame - 1), true);
    std::int64_t chunk = 50;  // steps per engine call, adapted to ~0.5 s for progress updates
    while (frame < sched.frames) {
      const std::int64_t target = sched.stepOfFrame(frame);
      std::int64_t runStep = sim.stepCount() - ck.bedSteps;
      while (runStep < target) {
        const std::int64_t nSteps = std::min(chunk, target - runStep);
        const auto t0 = std::chrono::steady_clock::now();
        Health h = sim.step(nSteps);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!h.ok()) {
          ::fsync(jfd);
          return fail("engine health check at run step " + std::to_string(h.step - ck.bedSteps) + ": " + h.message +
                      " (last good checkpoint kept: " + (fs::exists(ckptPath) ? ckptPath.string() : "none, the bed") + ")");
        }
        runStep = sim.stepCount() - ck.bedSteps;
        if (stopRequested()) {
          ::fsync(jfd);
          ck.frames = frame;
          ck.state = sim.checkpoint();
          atomicWrite(ckptPath, encode(ck));
          const double f = static_cast<double>(runStep) / static_cast<double>(sched.totalSteps());
          writeStatus(dir, "stopped", frame, sched.frames, f, -1, progress.rate(), "stopped by SIGTERM");
          log.line("run " + spec.id + ": stopped by SIGTERM at run step " + std::to_string(runStep) + " of " +
                   std::to_string(sched.totalSteps()) + " (after frame " + std::to_string(frame - 1) +
                   "); checkpoint written, the next run resumes there");
          return RunOutcome::Stopped;
        }
        if (wall > 0) chunk = std::clamp<std::int64_t>(static_cast<std::int64_t>(nSteps * 0.5 / wall), 1, 1 << 20);
        progress.update(runStep, false);
        writeStatus(dir, "running", frame, sched.frames, progress.fraction(), progress.eta_s(), progress.rate(), "");
      }
      appendFrame(runStep);
      ++frame;
      if (options.stopAfterFrames >= 0 && frame - firstFrame >= options.stopAfterFrames && frame < sched.frames) {
        log.line("run " + spec.id + ": stopped after frame " + std::to_string(frame - 1) + " (as asked)");
        return RunOutcome::Stopped;
      }
      if ((frame - 1) % sched.checkpointEvery == 0 && frame < sched.frames) {
        ::fsync(jfd);
        ck.frames = frame;
        ck.state = sim.checkpoint();
        atomicWrite(ckptPath, encode(ck));
        log.file() << utcNow() << "  run " << spec.id << ": checkpoint at frame " << frame - 1 << "\n" << std::flush;
      }
    }
    ::fsync(jfd);
    progress.finish();

    // Journal -> run.h5 (+ run.xdmf), then the journal goes.
    RunMeta meta;
    meta.runId = spec.id;
    meta.bedId = spec.bedId;
    meta.study = spec.study;
    meta.label = spec.label;
    meta.radius_m = spec.sim.drum.radius_m;
    meta.length_m = spec.sim.drum.length_m;
    meta.rpm = spec.sim.drum.rpm;
    meta.paperRpm = spec.paperRpm;
    meta.froudeReferenceRadius_m = spec.froudeReferenceRadius_m;
    meta.volumeRatio = spec.fill.volumeRatio;
    meta.fillFraction = spec.fill.fillFraction;
    meta.bigDMin_m = spec.sim.big.dMin_m;
    meta.bigDMax_m = spec.sim.big.dMax_m;
    meta.smallDMin_m = spec.sim.small.dMin_m;
    meta.smallDMax_m = spec.sim.small.dMax_m;
    meta.density_kgpm3 = spec.sim.material.density_kgpm3;
    meta.dt_s = dt;
    meta.gravity_mps2 = spec.sim.integration.gravity_mps2;
    meta.revolutions = spec.run.revolutions;
    meta.framesPerRevolution = spec.run.framesPerRevolution;
    meta.seed = static_cast<std::int64_t>(spec.fill.seed);
    meta.achievedFillFraction = bed.report.fillFraction;
    meta.achievedPackingFraction = bed.report.packingFraction;
    meta.nBig = bed.report.nBig;
    meta.nSmall = bed.report.nSmall;
    meta.paramsYaml = readAll(paramsPath);
    sim.copyState(state);
    meta.particleRadius_m = state.radius_m;
    meta.species.resize(n);
    for (std::size_t i = 0; i < n; ++i) meta.species[i] = static_cast<std::uint8_t>(state.species[i]);
    Provenance prov;
    prov.drumsegVersion = engineVersion();
#ifdef DRUMSEG_GIT_REVISION
    prov.gitRevision = DRUMSEG_GIT_REVISION;
#endif
#ifdef DRUMSEG_COMPILER
    prov.compiler = DRUMSEG_COMPILER;
#endif
    prov.host = hostName();
    prov.startTime = ck.startTime;
    prov.endTime = utcNow();
    prov.resumed = ck.resumed;
    prov.threads = sim.threads();  // integration.threads resolved (0 = all cores)
    const int rfd = ::open(journalPath.c_str(), O_RDONLY | O_CLOEXEC);
    if (rfd < 0) return fail(fileError("read", journalPath, errno).what());
    struct Closer readCloser{rfd};
    writeRunFile(h5Path.string(), meta, prov, static_cast<std::size_t>(sched.frames), [&](std::size_t i, FrameRecord& r) {
      const ssize_t got = ::pread(rfd, buf.data(), rec, static_cast<off_t>(i) * static_cast<off_t>(rec));
      if (got < 0) throw fileError("read", journalPath, errno);
      if (static_cast<std::size_t>(got) != rec)
        throw std::runtime_error(journalPath.string() + ": fewer frames than expected (frame " + std::to_string(i) +
                                 " of " + std::to_string(sched.frames) + " is missing)");
      JournalHeader jh;
      std::memcpy(&jh, buf.data(), sizeof jh);
      r.step = jh.step;
      r.time_s = jh.time_s;
      r.drumAngle_rad = jh.drumAngle_rad;
      r.revolutions = jh.revolutions;
      r.kineticEnergy_J = jh.kineticEnergy_J;
      r.potentialEnergy_J = jh.potentialEnergy_J;
      const float* f = reinterpret_cast<const float*>(buf.data() + sizeof jh);
      r.position.assign(f, f + 3 * n);
      r.velocity.assign(f + 3 * n, f + 6 * n);
      r.angularVelocity.assign(f + 6 * n, f + 9 * n);
    });
    removeFile(journalPath);
    // The final state stays as checkpoint.bin, so a longer run could continue from it.
    ck.frames = sched.frames;
    ck.state = sim.checkpoint();
    atomicWrite(ckptPath, encode(ck));
    writeStatus(dir, "done", sched.frames, sched.frames, 1.0, 0, progress.rate(), "");
    log.line("run " + spec.id + ": done, " + std::to_string(sched.frames) + " frames in " + h5Path.string() +
             (ck.resumed.empty() ? std::string() : " (resumed: " + ck.resumed + ")"));
    return RunOutcome::Done;
  } catch (const StudyError&) {
    throw;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

}  // namespace drumseg::study
