// Pooling several POV-Ray pictures into one validation sample (photo_validate.h poolScores):
// counts add, the pooled concentration error is that of the summed counts (not the mean of the
// pictures'), the sub-image mean is weighted by each picture's number of sub-images, and the
// index errors are per picture (mean and max).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "study/imaging/photo_validate.h"

namespace {

using namespace drumseg;

imaging::ScoredPhoto scored(int trueBig, int trueSmall, int detBig, int detSmall, int subImages,
                            double subImageError, double visibleRelError) {
  imaging::ScoredPhoto s;
  auto& w = s.table.whole;
  w.trueBig = trueBig;
  w.trueSmall = trueSmall;
  w.detectedBig = detBig;
  w.detectedSmall = detSmall;
  w.recognisedBig = detBig / 2;
  w.recognisedSmall = detSmall / 2;
  s.table.subImageTotals = w;
  s.table.subImagesUsed = subImages;
  s.table.subImageMeanConcentrationError = subImageError;
  s.visibleIndexRelativeError = visibleRelError;
  s.table.visibleIndexError = 0.1 * visibleRelError;
  return s;
}

TEST(PhotoPool, CountsAddAndErrorsComeFromThePooledCounts) {
  const std::vector<imaging::ScoredPhoto> pictures{scored(100, 300, 80, 360, 10, 0.02, 0.3),
                                                   scored(300, 900, 320, 900, 30, 0.06, 0.1)};
  imaging::ImageMixingOptions mixing;  // nominal 1.8 mm / 0.85 mm
  const imaging::PooledScore p = imaging::poolScores(pictures, mixing);
  EXPECT_EQ(p.whole.trueBig, 400);
  EXPECT_EQ(p.whole.trueSmall, 1200);
  EXPECT_EQ(p.whole.detectedBig, 400);
  EXPECT_EQ(p.whole.detectedSmall, 1260);
  EXPECT_EQ(p.subImagesUsed, 40);
  EXPECT_DOUBLE_EQ(p.whole.bigRecognition(), (40.0 + 160.0) / 400.0);
  // (10 x 0.02 + 30 x 0.06) / 40
  EXPECT_NEAR(p.subImageMeanConcentrationError, 0.05, 1e-12);
  EXPECT_NEAR(p.meanVisibleIndexRelativeError, 0.2, 1e-12);
  EXPECT_NEAR(p.maxVisibleIndexRelativeError, 0.3, 1e-12);
  EXPECT_NEAR(p.meanVisibleIndexError, 0.02, 1e-12);
  // c = Ns ds^3 / (Ns ds^3 + Nb db^3) of the sums: true 1200 small / 400 big, image 1260 / 400.
  const double r = std::pow(0.85 / 1.8, 3);
  const double cTrue = 1200 * r / (1200 * r + 400), cImage = 1260 * r / (1260 * r + 400);
  EXPECT_NEAR(p.smallConcentrationError, std::abs(cImage - cTrue) / cTrue, 1e-12);
}

}  // namespace
