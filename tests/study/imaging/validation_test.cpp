// study/imaging/validation: the paper's accuracy check (19 sub-images of 150x150 px) on renders
// of a known bed: recognition >= 99% of big and small front beads without noise, the index from
// the image within 0.01 of the particle-based surface index, and how noise and uneven lighting
// degrade it (printed).
#include "study/imaging/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/study/imaging/test_beds.h"

namespace {

using namespace drumseg;

const imaging::testing::TestBed& bed() {
  static const imaging::testing::TestBed b = imaging::testing::makeTestBed();
  return b;
}

imaging::PhotoValidation run(const imaging::PhotoValidationOptions& o) {
  return imaging::validatePhotoMethod(bed().position_m, bed().diameter_m, bed().isSmall,
                                      bed().drumRadius_m, bed().drumLength_m, o);
}

void print(const char* label, const imaging::PhotoValidation& v) {
  const auto& w = v.whole;
  const auto& s = v.subImageTotals;
  std::printf(
      "%s: threshold %d, big >= %d px | whole: big %d/%d recognised (%.2f%%), small %d/%d "
      "(%.2f%%), count rates %.2f%% / %.2f%%, false %d | small conc. error %.2f%% | M image "
      "%.4f vs surface %.4f (error %.4f, %.2f%%) | %d sub-images: big %d->%d (%.2f%%), small "
      "%d->%d (%.2f%%), conc. error %.2f%%\n",
      label, v.spotsUsed.threshold, v.spotsUsed.bigMinArea_px, w.recognisedBig, w.trueBig,
      100 * w.bigRecognition(), w.recognisedSmall, w.trueSmall, 100 * w.smallRecognition(),
      100 * w.bigCountRate(), 100 * w.smallCountRate(), w.unmatchedDetections,
      100 * v.smallConcentrationError, v.imageIndex.weightedLacey, v.surfaceIndex.weightedLacey,
      v.indexError, 100 * v.indexRelativeError, v.subImagesUsed, s.trueBig, s.detectedBig,
      100 * s.bigCountRate(), s.trueSmall, s.detectedSmall, 100 * s.smallCountRate(),
      100 * v.subImageMeanConcentrationError);
}

TEST(PhotoValidation, CleanRenderMeetsThePaperAccuracy) {
  const imaging::PhotoValidation v = run({});
  print("clean", v);
  EXPECT_EQ(v.whole.trueBig + v.whole.trueSmall, bed().frontCount);
  EXPECT_GE(v.whole.bigRecognition(), 0.99);
  EXPECT_GE(v.whole.smallRecognition(), 0.99);
  EXPECT_GE(v.whole.bigCountRate(), 0.99);
  EXPECT_GE(v.whole.smallCountRate(), 0.99);
  EXPECT_LT(v.smallConcentrationError, 0.02);
  EXPECT_LT(v.indexError, 0.01);
  EXPECT_NEAR(v.visibleIndex.weightedLacey, v.surfaceIndex.weightedLacey, 1e-12);  // same layer
  EXPECT_GT(v.surfaceIndex.weightedLacey, 0.05);  // the bed is segregated: a real test
  EXPECT_EQ(v.subImagesUsed, 19);
  EXPECT_GE(v.subImageTotals.bigRecognition(), 0.99);
  EXPECT_GE(v.subImageTotals.smallRecognition(), 0.99);
  EXPECT_EQ(v.notRecognised_px.size(),
            static_cast<std::size_t>(v.whole.trueBig - v.whole.recognisedBig +
                                     v.whole.trueSmall - v.whole.recognisedSmall));
  const render::Image figure = imaging::validationFigure(v);
  EXPECT_EQ(figure.width, 1920);
  EXPECT_EQ(figure.channels, 3);
}

TEST(PhotoValidation, CalibratedThresholdsDoAsWell) {
  imaging::PhotoValidationOptions o;
  o.calibrate = true;
  const imaging::PhotoValidation v = run(o);
  print("calibrated", v);
  EXPECT_GE(v.calibrationX_px, 0);
  EXPECT_GE(v.whole.bigRecognition(), 0.99);
  EXPECT_GE(v.whole.smallRecognition(), 0.99);
  EXPECT_LT(v.indexError, 0.01);
}

TEST(PhotoValidation, NoiseAndUnevenLightDegradeGracefully) {
  imaging::PhotoValidationOptions o;
  o.calibrate = true;
  o.photo.noiseSigma = 8;
  o.photo.illuminationGradient = 0.4;
  o.photo.vignette = 0.2;
  const imaging::PhotoValidation moderate = run(o);
  print("noise 8, gradient 0.4, vignette 0.2", moderate);
  EXPECT_GE(moderate.whole.bigRecognition(), 0.98);
  EXPECT_GE(moderate.whole.smallRecognition(), 0.98);
  EXPECT_LT(moderate.indexError, 0.015);

  // Harsh: the bottom of the drum gets ~0.37 of the light at its centre, so the dimmest
  // highlights shrink or fall below the threshold: big beads are lost or read as small (the
  // paper: "the errors ... mainly come from non-uniform illumination"). Bounds = measured
  // values (0.917, 0.969, 0.0048) less a margin, to catch regressions.
  o.photo.noiseSigma = 20;
  o.photo.illuminationGradient = 0.8;
  o.photo.vignette = 0.4;
  const imaging::PhotoValidation harsh = run(o);
  print("noise 20, gradient 0.8, vignette 0.4", harsh);
  EXPECT_GE(harsh.whole.bigRecognition(), 0.85);
  EXPECT_GE(harsh.whole.smallRecognition(), 0.93);
  EXPECT_LT(harsh.indexError, 0.015);
  EXPECT_LT(harsh.whole.bigRecognition(), moderate.whole.bigRecognition());

  // Noise alone (the highlights saturate, the bodies stay far below the threshold): robust,
  // as the paper says of the method.
  imaging::PhotoValidationOptions noisy;
  noisy.photo.noiseSigma = 20;
  const imaging::PhotoValidation n = run(noisy);
  print("noise 20 alone", n);
  EXPECT_GE(n.whole.bigRecognition(), 0.99);
  EXPECT_GE(n.whole.smallRecognition(), 0.98);
}

// A settled DEM bed has beads a few tenths of a mm off the plate: the camera sees them, the
// 0.1 mm surface layer does not hold them. Recognition counts them (the visible layer); the
// index is still compared with the surface layer's.
TEST(PhotoValidation, BeadsJustBehindThePlateAreSeenAndCounted) {
  imaging::testing::TestBedOptions bo;
  bo.nearFraction = 0.2;
  bo.seed = 11;
  const auto b = imaging::testing::makeTestBed(bo);
  const imaging::PhotoValidation v = imaging::validatePhotoMethod(
      b.position_m, b.diameter_m, b.isSmall, b.drumRadius_m, b.drumLength_m, {});
  print("20% of the front beads 0.12-0.25 mm off the plate", v);
  EXPECT_EQ(v.whole.trueBig + v.whole.trueSmall, b.frontCount);
  EXPECT_NEAR(v.surfaceLayerBeads, 0.8 * b.frontCount, 0.02 * b.frontCount);
  EXPECT_GE(v.whole.bigRecognition(), 0.99);
  EXPECT_GE(v.whole.smallRecognition(), 0.99);
  EXPECT_GE(v.whole.bigCountRate(), 0.99);
  EXPECT_GE(v.whole.smallCountRate(), 0.99);
  // The method against the layer it sees; the surface layer is a random 80% of it, whose
  // index differs by its own sampling (printed, and bounded loosely).
  std::printf("M visible layer %.4f, error %.4f\n", v.visibleIndex.weightedLacey,
              v.visibleIndexError);
  EXPECT_LT(v.visibleIndexError, 0.01);
  EXPECT_LT(v.indexError, 0.03);
}

TEST(PhotoValidation, RefusesMismatchedInput) {
  std::vector<Eigen::Vector3d> pos(3);
  std::vector<double> d(2, 1e-3);
  std::vector<std::uint8_t> s(3, 0);
  EXPECT_THROW(imaging::validatePhotoMethod(pos, d, s, 0.1, 0.01, {}), std::invalid_argument);
}

}  // namespace

// An index that could not be computed gives an undefined relative error, not 0 (a perfect score).
TEST(Validation, RelativeErrorOfAnUndefinedIndexIsUndefined) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(drumseg::imaging::relativeIndexError(nan, 0.1)));
  EXPECT_TRUE(std::isnan(drumseg::imaging::relativeIndexError(0.01, nan)));
  EXPECT_DOUBLE_EQ(drumseg::imaging::relativeIndexError(0.01, 0.1), 0.1);
  EXPECT_EQ(drumseg::imaging::relativeIndexError(0.01, 0.0), 0.0);
}

// Two cells of the index's grid (10 mm, a 100 mm drum at 5.76 px/mm: cells of 57.6 px from the
// drum square's corner at (192, 12) px). Cell (5, 5) holds 20 small + 2 big visible beads, all
// detected; cell (3, 4) 30 small + 3 big, of which 24 small + 3 big detected. With the nominal
// diameters (volumes 0.85^3 = 0.614125 and 1.8^3 = 5.832 mm^3, a big bead = 9.49644 equivalents):
// cell (3, 4): c_vis = 18.42375 / 35.91975 = 0.512914, c_img = 14.739 / 32.235 = 0.457236,
// |dc| / c_vis = 0.108553; mean over the two cells 0.054276; rms weighted by the visible
// equivalents (38.9929 and 58.4893): 0.055678 x sqrt(58.4893 / 97.4822) = 0.043128.
TEST(Validation, CellConcentrationErrorOnTheIndexGrid) {
  imaging::ImageMixingOptions mixing;
  mixing.drumRadius_m = 0.05;
  const imaging::DrumCircle drum{480, 300, 288};
  std::vector<imaging::TrueBead> beads;
  std::vector<imaging::Detection> detections;
  auto put = [&](double x, double y, int small, int big, int smallFound, int bigFound) {
    for (int k = 0; k < small + big; ++k) beads.push_back({x + 0.1 * k, y, 2.4, k < small});
    for (int k = 0; k < smallFound + bigFound; ++k) {
      imaging::Detection d;
      d.x_px = x + 0.1 * k;
      d.y_px = y;
      d.beadClass = k < smallFound ? imaging::BeadClass::Small : imaging::BeadClass::Big;
      detections.push_back(d);
    }
  };
  put(500, 280, 20, 2, 20, 2);  // x = +3.5 mm, y = +3.5 mm: cell (5, 5)
  put(410, 330, 30, 3, 24, 3);  // x = -12.2 mm, y = -5.2 mm: cell (3, 4)
  const imaging::CellConcentrationError e =
      imaging::cellConcentrationError(beads, detections, drum, mixing);
  EXPECT_EQ(e.cells, 2);
  EXPECT_NEAR(e.meanRelative, 0.054276, 2e-6);
  EXPECT_NEAR(e.rms, 0.043128, 2e-6);
  // A cell under the index's 10 equivalents (5 small beads) is left out, as the index leaves it.
  put(700, 300, 5, 0, 0, 0);
  EXPECT_EQ(imaging::cellConcentrationError(beads, detections, drum, mixing).cells, 2);
}
