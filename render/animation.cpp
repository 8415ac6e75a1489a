#include "render/animation.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

extern char** environ;

namespace drumseg::render {

namespace {

std::filesystem::path framePath(const AnimationOptions& o, std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%05zu.png", k);
  return o.folder / (o.stem + buf);
}

// Runs argv[0] with the arguments; returns the exit status, or -1 when it could not start.
int runProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

std::optional<std::filesystem::path> findFfmpeg() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view rest(path);
  while (true) {
    const auto colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    if (!dir.empty()) {
      const std::filesystem::path candidate = std::filesystem::path(dir) / "ffmpeg";
      if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate))
        return candidate;
    }
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return std::nullopt;
}

AnimationResult writeAnimation(
    std::size_t frameCount,
    const std::function<void(std::size_t, const std::filesystem::path&)>& drawFrame,
    const AnimationOptions& options) {
  if (frameCount == 0) throw std::invalid_argument("animation: no frame to write");
  if (options.folder.empty()) throw std::invalid_argument("animation: folder is empty");
  if (!(options.framesPerSecond > 0.0 && options.framesPerSecond <= 240.0))
    throw std::invalid_argument("animation framesPerSecond = " +
                                std::to_string(options.framesPerSecond) +
                                ": must be in (0, 240]");
  std::error_code ec;
  std::filesystem::create_directories(options.folder, ec);
  if (ec)
    throw std::runtime_error("animation: cannot create folder " + options.folder.string() + ": " +
                             ec.message());
  AnimationResult result;
  for (std::size_t k = 0; k < frameCount; ++k) {
    const auto path = framePath(options, k);
    drawFrame(k, path);
    if (!std::filesystem::exists(path))
      throw std::runtime_error("animation: frame " + std::to_string(k) + " was not written to " +
                               path.string());
    result.frames.push_back(path);
  }
  if (!options.mp4) {
    result.mp4Note = "MP4 not requested";
    return result;
  }
  const auto ffmpeg = findFfmpeg();
  if (!ffmpeg) {
    result.mp4Note = "ffmpeg not found on PATH; PNG frames only";
    return result;
  }
  const auto mp4 = options.folder / (options.stem + ".mp4");
  auto tmp = mp4;
  tmp += ".tmp";
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", options.framesPerSecond);
  // Even width and height: yuv420p (needed by browsers) halves the chroma resolution.
  const std::vector<std::string> args = {
      ffmpeg->string(), "-y", "-loglevel", "error", "-framerate", fps, "-i",
      (options.folder / (options.stem + "_%05d.png")).string(), "-vf",
      "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4",
      tmp.string()};
  const int status = runProcess(args);
  if (status != 0 || !std::filesystem::exists(tmp)) {
    std::filesystem::remove(tmp, ec);
    result.mp4Note = ffmpeg->string() + (status < 0 ? " could not be started"
                                                    : " failed with exit status " +
                                                          std::to_string(status)) +
                     "; PNG frames only";
    return result;
  }
  std::filesystem::rename(tmp, mp4, ec);
  if (ec) throw std::runtime_error("animation: cannot rename " + tmp.string() + " to " +
                                   mp4.string() + ": " + ec.message());
  result.mp4 = mp4;
  return result;
}

AnimationResult writeAnimation(OffscreenContext& context, std::span<const SnapshotScene> frames,
                               const SnapshotStyle& style, const AnimationOptions& options) {
  return writeAnimation(
      frames.size(),
      [&](std::size_t k, const std::filesystem::path& path) {
        writeSnapshot(context, frames[k], style, path);
      },
      options);
}

}  // namespace drumseg::render
