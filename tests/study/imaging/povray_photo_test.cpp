// study/imaging on POV-Ray photos (render/povray_scene.h): a handful of glass beads at known
// positions is rendered and read by the method as a user runs it (drum from the rim, calibration
// on one 150x150 px window, the same detector), each bead with its class; and on a small dense
// bed the recognition stays above the bound measured once (see RecognitionOnASmallBed). Skipped,
// saying so, where the povray program is not installed (.setup/deps.sh test installs it).
#include <gtest/gtest.h>

#include <chrono>

#include "render/povray_render.h"
#include "study/imaging/camera_effects.h"
#include "study/imaging/photo_validate.h"
#include "tests/study/imaging/povray_test_beds.h"

namespace {

using namespace drumseg;

// A 30 mm drum at twice the paper's scale (11.52 px/mm, 576x360 px, a 150 px window fits
// inside), where a small bead's highlight covers a pixel or more.
imaging::BedFrame handful() {
  imaging::BedFrame f;
  f.drumRadius_m = 0.015;
  f.drumLength_m = 0.01;
  // A 5 x 5 grid at 2.5 mm spacing around the centre, big and small alternating, every bead
  // against the front plate.
  for (int i = 0; i < 25; ++i) {
    const bool small = i % 2 == 1;
    const double d = small ? 0.85e-3 : 1.8e-3;
    f.position_m.emplace_back(2.5e-3 * (i % 5 - 2), 2.5e-3 * (i / 5 - 2), 0.5 * f.drumLength_m - 0.5 * d);
    f.diameter_m.push_back(d);
    f.isSmall.push_back(small ? 1 : 0);
  }
  f.velocity_mps.assign(f.position_m.size(), Eigen::Vector3d::Zero());
  return f;
}

TEST(PovrayPhoto, HandfulOfBeadsFoundWithTheirClasses) {
  REQUIRE_POVRAY();
  const imaging::BedFrame frame = handful();
  const auto start = std::chrono::steady_clock::now();
  imaging::PovrayPhotoOptions po;
  po.scene.camera.pxPerMetre = 11520;
  const imaging::PovrayPhoto photo = imaging::renderPovrayPhoto(frame, po);
  std::printf("handful: %dx%d px rendered in %.1f s\n", photo.picture.width, photo.picture.height,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  ASSERT_EQ(photo.picture.width, 576);
  ASSERT_EQ(photo.picture.height, 360);
  imaging::PhotoValidateOptions o;
  o.subImages.count = 0;
  o.mixing.grid.cellSize_m = 0.004;
  const imaging::ScoredPhoto s = imaging::scorePhoto(photo.picture, photo, frame, o);
  ASSERT_EQ(s.method.failure, "");
  // The drum found from the rim within 1 px of the camera's circle.
  EXPECT_LT(s.drumCentreError_px, 1.0);
  EXPECT_LT(std::abs(s.drumRadiusError_px), 1.0);
  const auto& w = s.table.whole;
  EXPECT_EQ(w.trueBig, 13);
  EXPECT_EQ(w.trueSmall, 12);
  EXPECT_EQ(w.recognisedBig, 13) << "threshold " << s.method.spots.threshold << ", big from "
                                 << s.method.spots.bigMinArea_px << " px";
  // Measured: 11 of 12 small; every matched detection of the right class. A glass bead also
  // shows a second, refracted glint at its bottom, which the method counts as a small bead:
  // at most one such extra spot per bead.
  EXPECT_GE(w.recognisedSmall, 11);
  EXPECT_EQ(w.bigSeenAsSmall, 0);
  EXPECT_EQ(w.smallSeenAsBig, 0);
  EXPECT_LE(w.unmatchedDetections, 25);
}

TEST(PovrayPhoto, RecognitionOnASmallBed) {
  REQUIRE_POVRAY();
  const imaging::BedFrame frame = imaging::testing::smallPovrayBed();
  const imaging::PovrayPhoto photo = imaging::renderPovrayPhoto(frame, {});
  imaging::PhotoValidateOptions o;
  o.subImages.count = 0;
  o.mixing.grid.cellSize_m = 0.004;
  o.mixing.grid.minOccupancy = 5;
  const imaging::ScoredPhoto s = imaging::scorePhoto(photo.picture, photo, frame, o);
  ASSERT_EQ(s.method.failure, "");
  const auto& w = s.table.whole;
  std::printf("small bed: %d big, %d small visible; recognised %.2f%% / %.2f%%, threshold %d, "
              "big from %d px, %d unmatched\n",
              w.trueBig, w.trueSmall, 100 * w.bigRecognition(), 100 * w.smallRecognition(),
              s.method.spots.threshold, s.method.spots.bigMinArea_px, w.unmatchedDetections);
  EXPECT_GT(w.trueBig, 20);
  EXPECT_GT(w.trueSmall, 100);
  // Measured once (2x2 supersampling, default lamp): 90/107 big (84.1%), 689/1070 small
  // (64.4%). The bounds are three binomial standard errors below: 84.1 - 3 x 3.5 = 73% and
  // 64.4 - 3 x 1.5 = 60%. Recognition well below the paper's 99% is the finding (small
  // highlights are about a pixel at 5.76 px/mm), not a test tolerance.
  EXPECT_GE(w.bigRecognition(), 0.73);
  EXPECT_GE(w.smallRecognition(), 0.60);
}

TEST(CameraEffects, NoiseHasItsSigmaAndJpegKeepsAFlatPicture) {
  render::Image flat(200, 200, 3, 128);
  imaging::CameraEffects e;
  e.noiseSigma = 8;
  const render::Image noisy = imaging::applyCameraEffects(flat, e);
  double sum = 0, sum2 = 0;
  for (std::uint8_t v : noisy.pixels) {
    sum += v;
    sum2 += double(v) * v;
  }
  const double n = noisy.pixels.size(), mean = sum / n;
  // 120,000 samples: the sample sigma within 2% of 8, the mean within 0.1 of 128.
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 8.0, 0.16);
  EXPECT_NEAR(mean, 128.0, 0.1);
  const render::Image jpeg = imaging::jpegRoundTrip(flat, 50);
  for (std::uint8_t v : jpeg.pixels) ASSERT_NEAR(v, 128, 1);
  e.noiseSigma = -1;
  EXPECT_THROW(imaging::checkCameraEffects(e), std::invalid_argument);
}

}  // namespace
