// An animation of a run: a numbered PNG sequence and, when `ffmpeg` is on PATH, an MP4 made
// from it (H.264, yuv420p so that browsers play it). No ffmpeg: the PNGs only, and the result
// says why there is no MP4.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "render/context.h"
#include "render/snapshot.h"

namespace drumseg::render {

struct AnimationOptions {
  std::filesystem::path folder;  // frames go to folder/<stem>_00000.png, ...
  std::string stem = "frame";
  double framesPerSecond = 10.0;  // (0, 240]
  bool mp4 = true;                // try to make folder/<stem>.mp4
};

struct AnimationResult {
  std::vector<std::filesystem::path> frames;
  std::optional<std::filesystem::path> mp4;  // set when the MP4 was written
  std::string mp4Note;                       // why there is no MP4 (empty when there is one)
};

// The ffmpeg executable found on PATH, if any.
std::optional<std::filesystem::path> findFfmpeg();

// Frames drawn by the caller: drawFrame(k, path) must write frame k's PNG at path. This lets a
// caller load one frame at a time (from HDF5) instead of holding them all. Throws
// std::invalid_argument for frameCount 0, an empty folder or a frame rate outside (0, 240].
AnimationResult writeAnimation(
    std::size_t frameCount,
    const std::function<void(std::size_t, const std::filesystem::path&)>& drawFrame,
    const AnimationOptions& options);

// Frames that are snapshots already in memory.
AnimationResult writeAnimation(OffscreenContext& context, std::span<const SnapshotScene> frames,
                               const SnapshotStyle& style, const AnimationOptions& options);

}  // namespace drumseg::render
