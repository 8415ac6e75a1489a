// `drumseg photo` on a POV-Ray render at the paper's scale (5.76 px/mm, small beads' highlights
// 1-2 px), with the paper's method (--method bright-spot, its other options default): it finds
// the drum and both bead classes, with the threshold and classes calibrated on a 150x150 px
// window of the bed as the paper's step 4 does; and with the default options (the bead-body
// method) on the same picture. Before
// the automatic calibration, the fixed threshold 215 and 9 px boundary read the project's own
// 1920x1200 POV-Ray example (out/photo_validation/render.png) as 5 big and 692 small beads of
// 1292 big and 20863 small visible. Skipped, saying so, where povray is not installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "render/image_io.h"
#include "study/imaging/photo_command.h"
#include "study/imaging/photo_validate.h"
#include "study/imaging/visibility.h"
#include "tests/study/imaging/povray_test_beds.h"
#include "tests/study/test_util.h"

namespace {

namespace fs = std::filesystem;
using namespace drumseg;

std::vector<std::string> csvRow(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(item);
  return out;
}

// <stem>_detections.csv back into detections (x_px,y_px,class,area_px,peak_gray,ambiguous).
std::vector<imaging::Detection> readDetections(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<imaging::Detection> out;
  while (std::getline(in, line)) {
    const auto v = csvRow(line);
    imaging::Detection d;
    d.x_px = std::stod(v.at(0));
    d.y_px = std::stod(v.at(1));
    d.beadClass = v.at(2) == "small" ? imaging::BeadClass::Small : imaging::BeadClass::Big;
    d.area_px = std::stoi(v.at(3));
    d.peakGray = std::stoi(v.at(4));
    out.push_back(d);
  }
  return out;
}

// PovrayPhoto.RecognitionOnASmallBed's bed: 107 big and 1070 small beads visible, rendered once.
const imaging::BedFrame& bedFrame() {
  static const imaging::BedFrame frame = imaging::testing::smallPovrayBed();
  return frame;
}
const imaging::PovrayPhoto& bedPhoto() {
  static const imaging::PovrayPhoto photo = imaging::renderPovrayPhoto(bedFrame(), {});
  return photo;
}

imaging::RecognitionCounts scoreAgainstVisible(const std::vector<imaging::Detection>& found) {
  const imaging::PovrayPhoto& photo = bedPhoto();
  std::vector<imaging::TrueBead> beads = imaging::visibleBeads(photo, bedFrame(), 0.5);
  const std::vector<int> match =
      imaging::matchDetections(beads, found, 1.0, photo.picture.width, photo.picture.height);
  return imaging::countInWindow(beads, found, match, 0, 0, photo.picture.width, photo.picture.height);
}

TEST(PhotoDefaultPovray, DefaultOptionsAreTheBeadBodyMethod) {
  REQUIRE_POVRAY();
  const imaging::PovrayPhoto& photo = bedPhoto();
  const study::testing::ScratchDir dir("photo_default_povray_body");
  const fs::path png = dir.path() / "bed.png", out = dir.path() / "out";
  render::writePng(photo.picture, png);
  ::testing::internal::CaptureStdout();
  imaging::photoCommand({png.string(), "--drum-radius-m", "0.03", "--out", out.string()});
  const std::string printed = ::testing::internal::GetCapturedStdout();
  std::cout << printed;
  EXPECT_NE(printed.find("method bead-body: bead radii "), std::string::npos) << printed;
  EXPECT_NE(printed.find("colours learnt on 150x150 window at ("), std::string::npos) << printed;
  EXPECT_NE(printed.find(": free surface: repose angle "), std::string::npos) << printed;
  const std::vector<imaging::Detection> found = readDetections(out / "bed_detections.csv");
  imaging::ImageMixingOptions mixing;
  mixing.drumRadius_m = 0.03;
  EXPECT_EQ(found.size(),
            imaging::runMethodAsUser(photo.picture, 150, imaging::PhotoMethod::BeadBody, mixing).detections.size());
  const imaging::RecognitionCounts w = scoreAgainstVisible(found);
  std::printf("bead-body on POV-Ray: %d big, %d small found; %d / %d visible; recognised %.2f%% / %.2f%%; %d unmatched\n",
              w.detectedBig, w.detectedSmall, w.trueBig, w.trueSmall, 100 * w.bigRecognition(),
              100 * w.smallRecognition(), w.unmatchedDetections);
  // Measured: 98/107 big (91.6%) and 646/1070 small (60.4%) recognised, 260 unmatched (before
  // the small scale of 0.75 and the hue test of issue 28: 99/107, 562/1070, 256); the bounds are
  // about three binomial standard errors below (85%, set at 92.5%, and 55%). This random test
  // bed's small beads sit apart over a dark back layer, unlike a settled bed's
  // (docs/photo_validation.md).
  EXPECT_GE(w.bigRecognition(), 0.85);
  EXPECT_GE(w.smallRecognition(), 0.55);
}

TEST(PhotoDefaultPovray, BrightSpotDefaultsFindTheDrumAndBothClasses) {
  REQUIRE_POVRAY();
  const imaging::BedFrame& frame = bedFrame();
  const imaging::PovrayPhoto& photo = bedPhoto();
  const study::testing::ScratchDir dir("photo_default_povray");
  const fs::path png = dir.path() / "bed.png", out = dir.path() / "out";
  render::writePng(photo.picture, png);
  ::testing::internal::CaptureStdout();
  imaging::photoCommand({png.string(), "--method", "bright-spot", "--drum-radius-m", "0.03", "--out", out.string()});
  const std::string printed = ::testing::internal::GetCapturedStdout();
  std::cout << printed;
  EXPECT_NE(printed.find("calibrated on the 150x150 window at ("), std::string::npos) << printed;

  // The drum circle: the camera's own (the inner rim seen through the plate) within 1 px.
  std::ifstream index(out / "bed_index.csv");
  std::string line;
  std::getline(index, line);
  std::getline(index, line);
  const auto row = csvRow(line);
  ASSERT_EQ(row.size(), 20u) << line;
  const auto& p = photo.rays.projection;
  const Eigen::Vector2d rim =
      imaging::apparentPixel(photo.rays, {frame.drumRadius_m, 0.0, photo.rays.plateInnerZ_m});
  EXPECT_NEAR(std::stod(row[3]), p.centreX_px, 1.0) << "drum_cx_px";
  EXPECT_NEAR(std::stod(row[4]), p.centreY_px, 1.0) << "drum_cy_px";
  EXPECT_NEAR(std::stod(row[5]), rim.x() - p.centreX_px, 1.0) << "drum_r_px";

  // The same detections as the method run as a user (photo_validate: calibrateOnBedWindow).
  const std::vector<imaging::Detection> found = readDetections(out / "bed_detections.csv");
  EXPECT_EQ(found.size(), imaging::runMethodAsUser(photo.picture, 150).detections.size());

  // Scored against the beads the camera sees.
  std::vector<imaging::TrueBead> beads = imaging::visibleBeads(photo, frame, 0.5);
  const std::vector<int> match =
      imaging::matchDetections(beads, found, 1.0, photo.picture.width, photo.picture.height);
  const imaging::RecognitionCounts w =
      imaging::countInWindow(beads, found, match, 0, 0, photo.picture.width, photo.picture.height);
  std::printf(
      "default photo on POV-Ray: %d big, %d small found; %d big, %d small visible; "
      "recognised %.2f%% / %.2f%%; %d small seen as big, %d big as small, %d unmatched\n",
      w.detectedBig, w.detectedSmall, w.trueBig, w.trueSmall, 100 * w.bigRecognition(),
      100 * w.smallRecognition(), w.smallSeenAsBig, w.bigSeenAsSmall, w.unmatchedDetections);
  // Measured once: 90/107 big (84.1%) and 689/1070 small (64.4%) recognised, the same as
  // PovrayPhoto.RecognitionOnASmallBed; the bounds are three binomial standard errors below
  // (73% and 60%). Before (threshold 215, big from 9 px) this picture read 0 big and 66 small.
  EXPECT_GE(w.bigRecognition(), 0.73);
  EXPECT_GE(w.smallRecognition(), 0.60);
  // The counts, measured 791 small (0.74x the visible) and 387 big (3.6x; 3.06x on the
  // 1920x1200 example): small beads whose highlight covers 2 px read as big (185 of 1070 here),
  // and at this 10:1 mix a tenth of the small beads is worth the whole big count. The bounds
  // keep both classes found and that known excess from growing (35% and 4.5x).
  EXPECT_NEAR(w.detectedSmall, w.trueSmall, 0.35 * w.trueSmall);
  EXPECT_GE(w.detectedBig, w.trueBig);
  EXPECT_LE(w.detectedBig, 4.5 * w.trueBig);
}

}  // namespace
