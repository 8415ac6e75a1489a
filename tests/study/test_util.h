// Helpers shared by the study tests: scratch folders and small files.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace drumseg::study::testing {

// A fresh folder under the system temp dir, removed when the test ends.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("drumseg_study_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void writeText(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The tiny drum of the runner tests: a few hundred beads, 0.3 revolutions at 30 rpm (30k steps,
// 7 frames, a checkpoint every 2).
inline const char* const kTinyStudy =
    "study: tiny\n"
    "drum: {radius_m: 0.008, length_m: 0.003}\n"
    "integration: {threads: 1, max_overlap_fraction: 0.5}\n"
    "fill: {seed: 3, max_settle_time_s: 0.3}\n"
    "run: {revolutions: 0.3, frames_per_revolution: 20, checkpoint_every_revolutions: 0.1}\n"
    "matrix:\n"
    "  drum.rpm: [30]\n";

// A shell command's exit code and its standard output and error together.
struct Shell {
  int rc = -1;
  std::string out;
};
inline Shell shellOutput(const std::string& command) {
  Shell s;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return s;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) s.out.append(buf, n);
  const int status = ::pclose(p);
  s.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return s;
}

}  // namespace drumseg::study::testing
