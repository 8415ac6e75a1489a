#include "render/animation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/render/pixels.h"

namespace drumseg::render {
namespace {

namespace fs = std::filesystem;

// PATH set for the duration of a test, restored after.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() {
    if (had_) setenv("PATH", old_.c_str(), 1);
    else unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

// Three frames of one bead moving round the drum: three PNGs, the bead where each frame put it.
std::vector<double> xs = {0.05, 0.0, -0.05}, ys = {0.0, 0.05, 0.0}, rs = {0.004, 0.004, 0.004};
std::vector<std::uint8_t> ss = {0, 0, 0};

std::vector<SnapshotScene> frames() {
  std::vector<SnapshotScene> out;
  for (int k = 0; k < 3; ++k) {
    SnapshotScene s;
    s.beads = {std::span(xs).subspan(k, 1), std::span(ys).subspan(k, 1),
               std::span(rs).subspan(k, 1), std::span(ss).subspan(k, 1)};
    s.drumRadius_m = 0.1;
    s.labels.revolution = 0.25 * k;
    out.push_back(s);
  }
  return out;
}

TEST(Animation, WritesNumberedFramesAndSkipsMp4WithoutFfmpeg) {
  unsetenv("DISPLAY");
  const fs::path dir = test::outDir() / "animation_plain";
  fs::remove_all(dir);
  fs::create_directories(dir / "bin");  // an empty PATH entry: no ffmpeg there
  ScopedPath path((dir / "bin").string());
  OffscreenContext ctx(64, 64);
  SnapshotStyle style;
  style.width_px = 400;
  style.height_px = 300;
  const auto scenes = frames();
  const AnimationResult r = writeAnimation(ctx, scenes, style, {dir, "run", 5.0, true});
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.frames[2].filename(), "run_00002.png");
  EXPECT_FALSE(r.mp4.has_value());
  EXPECT_NE(r.mp4Note.find("ffmpeg not found"), std::string::npos);
  const SnapshotGeometry g = snapshotGeometry(0.1, 400, 300, style.titleFontFraction);
  for (int k = 0; k < 3; ++k) {
    const test::Pixels p = test::load(r.frames[k]);
    const int x = static_cast<int>(g.centreX_px + xs[k] * g.pixelsPerMetre);
    const int y = static_cast<int>(g.centreY_px - ys[k] * g.pixelsPerMetre);
    EXPECT_EQ(test::classify(p.at(x, y)), test::Kind::Golden) << "frame " << k;
    EXPECT_FALSE(fs::exists(r.frames[k].string() + ".tmp"));
  }
}

// With an ffmpeg on PATH (here a stand-in script that records its arguments and writes the
// output file) the MP4 is made from the numbered frames and renamed into place.
TEST(Animation, CallsFfmpegOnTheFrameSequence) {
  const fs::path dir = test::outDir() / "animation_ffmpeg";
  fs::remove_all(dir);
  fs::create_directories(dir / "bin");
  const fs::path script = dir / "bin" / "ffmpeg";
  {
    std::ofstream f(script);
    f << "#!/bin/sh\necho \"$@\" > \"" << (dir / "args.txt").string()
      << "\"\nfor last; do :; done\necho fake > \"$last\"\n";
  }
  fs::permissions(script, fs::perms::owner_all);
  ScopedPath path((dir / "bin").string() + ":/usr/bin:/bin");
  ASSERT_EQ(findFfmpeg(), script);
  int drawn = 0;
  const AnimationResult r = writeAnimation(
      4,
      [&](std::size_t k, const fs::path& p) {
        std::ofstream(p) << "frame " << k;
        ++drawn;
      },
      {dir, "seq", 12.5, true});
  EXPECT_EQ(drawn, 4);
  ASSERT_TRUE(r.mp4.has_value()) << r.mp4Note;
  EXPECT_EQ(*r.mp4, dir / "seq.mp4");
  EXPECT_TRUE(fs::exists(dir / "seq.mp4"));
  EXPECT_FALSE(fs::exists(dir / "seq.mp4.tmp"));
  std::ifstream in(dir / "args.txt");
  std::stringstream args;
  args << in.rdbuf();
  EXPECT_NE(args.str().find("-framerate 12.5"), std::string::npos) << args.str();
  EXPECT_NE(args.str().find((dir / "seq_%05d.png").string()), std::string::npos) << args.str();
  EXPECT_NE(args.str().find("yuv420p"), std::string::npos) << args.str();
}

TEST(Animation, RejectsBadOptions) {
  auto noop = [](std::size_t, const fs::path&) {};
  EXPECT_THROW(writeAnimation(0, noop, {test::outDir(), "x", 10.0, false}), std::invalid_argument);
  EXPECT_THROW(writeAnimation(1, noop, {fs::path(), "x", 10.0, false}), std::invalid_argument);
  EXPECT_THROW(writeAnimation(1, noop, {test::outDir(), "x", 0.0, false}), std::invalid_argument);
  // A drawFrame that writes nothing is caught.
  EXPECT_THROW(writeAnimation(1, noop, {test::outDir() / "animation_none", "x", 10.0, false}),
               std::runtime_error);
}

}  // namespace
}  // namespace drumseg::render
