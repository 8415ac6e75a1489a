// The bead-body detector on pictures of discs at known centres and radii (disc_images.h): every
// disc found within 0.5 px of its centre and of the right class, nothing else found.
#include "study/imaging/bead_bodies.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "study/imaging/bead_colours.h"
#include "tests/study/imaging/disc_images.h"

namespace drumseg::imaging {
namespace {

using testing::Disc;

// A 100 mm drum at the paper's 5.76 px/mm in a 960x600 picture.
const DrumCircle kDrum{480, 300, 288};
BodyOptions paperScale() { return bodyRadiiForDrum(kDrum, 0.05, 1.8e-3, 0.85e-3); }

// Each disc's nearest detection: within 0.5 px and of its class; as many detections as discs.
void expectAllFound(const std::vector<Disc>& discs, const std::vector<Detection>& found) {
  EXPECT_EQ(found.size(), discs.size());
  int wrongClass = 0, far = 0;
  double worst = 0;
  for (const Disc& d : discs) {
    const Detection* best = nullptr;
    double bd = 1e9;
    for (const Detection& f : found) {
      const double r = std::hypot(f.x_px - d.x_px, f.y_px - d.y_px);
      if (r < bd) bd = r, best = &f;
    }
    ASSERT_NE(best, nullptr);
    worst = std::max(worst, bd);
    far += bd > 0.5;
    wrongClass += (best->beadClass == BeadClass::Big) != d.big;
  }
  EXPECT_EQ(far, 0) << "worst centre error " << worst << " px";
  EXPECT_EQ(wrongClass, 0);
}

TEST(BeadBodies, RadiiFromTheDrumScale) {
  const BodyOptions o = paperScale();
  EXPECT_NEAR(o.bigRadius_px, 0.9e-3 * 5760, 1e-9);     // 5.184 px
  EXPECT_NEAR(o.smallRadius_px, 0.425e-3 * 5760, 1e-9);  // 2.448 px
}

TEST(BeadBodies, SeparateGrayDiscsFoundBySizeWithinHalfAPixel) {
  const BodyOptions o = paperScale();
  const auto discs = testing::gridDiscs(480, 300, 288, 16, o.bigRadius_px, o.smallRadius_px, 0.4, 2.0,
                                        {170, 170, 170}, {170, 170, 170}, 7);
  ASSERT_GT(discs.size(), 900u);
  const render::Image image = testing::discImage(960, 600, discs);
  expectAllFound(discs, detectBeadBodies(image, kDrum, o, ClassColours{}));
}

TEST(BeadBodies, PackedColouredDiscsFoundByColour) {
  const BodyOptions o = paperScale();
  // Spacing 2 x the big radius + 3 px: neighbouring big discs 3 px apart. (Without the hue test
  // of step 5, the small scale at smallSizeFactor 0.75 found 4 maxima on golden discs' rims
  // against the dark gaps, 4.9 px from their centres.) (Discs 0.6 px apart
  // are all found, of the right class, but their neighbours move a quarter of the centres by
  // 0.5-1 px: the LoG reaches over the gap.)
  const auto discs = testing::gridDiscs(480, 300, 288, 2 * o.bigRadius_px + 3, o.bigRadius_px,
                                        o.smallRadius_px, 0.5, 0.3, {200, 160, 40}, {170, 90, 160}, 11);
  const render::Image image = testing::discImage(960, 600, discs);
  const LearntColours learnt = learnClassColours(image, kDrum, o);
  ASSERT_TRUE(learnt.colours.valid) << learnt.why;
  expectAllFound(discs, detectBeadBodies(image, kDrum, o, learnt.colours));
}

// Pairs of small discs of one colour touching (2% overlap, as in a settled bed), flat as glass
// shows them (rim as bright as the centre: no dark outline between the two), with a big disc of
// the other colour beside each pair: each small disc found within half a small radius of where
// it was drawn, of its class, and nothing else (the two LoG scales, sizeFactor 0.85 for the big
// and smallSizeFactor 0.75 for the small beads, resolve a touching pair into its two beads).
TEST(BeadBodies, TouchingSmallPairsOfOneColourResolved) {
  const BodyOptions o = paperScale();
  std::vector<Disc> discs;
  int k = 0;
  for (double y = 60; y <= 540; y += 24) {
    for (double x = 240; x <= 720; x += 24, ++k) {
      if (std::hypot(x - 480, y - 300) > 250) continue;
      const double a = (k % 4) * std::numbers::pi / 4;  // 0, 45, 90, 135 deg
      const double h = 0.98 * o.smallRadius_px;
      discs.push_back(
          {x - h * std::cos(a), y - h * std::sin(a), o.smallRadius_px, {170, 90, 160}, false, 1.0});
      discs.push_back(
          {x + h * std::cos(a), y + h * std::sin(a), o.smallRadius_px, {170, 90, 160}, false, 1.0});
      discs.push_back({x + 11, y + 1, o.bigRadius_px, {200, 160, 40}, true, 1.0});
    }
  }
  ASSERT_GT(discs.size(), 900u);
  const render::Image image = testing::discImage(960, 600, discs);
  const LearntColours learnt = learnClassColours(image, kDrum, o);
  ASSERT_TRUE(learnt.colours.valid) << learnt.why;
  const auto found = detectBeadBodies(image, kDrum, o, learnt.colours);
  EXPECT_EQ(found.size(), discs.size());
  int far = 0, wrongClass = 0;
  for (const Disc& d : discs) {
    double best = 1e9;
    const Detection* at = nullptr;
    for (const Detection& f : found) {
      const double r = std::hypot(f.x_px - d.x_px, f.y_px - d.y_px);
      if (r < best) best = r, at = &f;
    }
    ASSERT_NE(at, nullptr);
    far += best > 0.5 * d.r_px;
    wrongClass += (at->beadClass == BeadClass::Big) != d.big;
  }
  EXPECT_EQ(far, 0);
  EXPECT_EQ(wrongClass, 0);
}

TEST(BeadBodies, GlareLargerThanABeadIsNoBead) {
  const BodyOptions o = paperScale();
  std::vector<Disc> discs = {{400, 300, o.bigRadius_px, {170, 170, 170}, true},
                             {560, 300, o.smallRadius_px, {170, 170, 170}, false}};
  // A saturated blob of 30 px radius (a reflection: 2827 px, 34x a big bead's disc).
  std::vector<Disc> withGlare = discs;
  withGlare.push_back({480, 420, 30, {255, 255, 255}, true});
  render::Image image = testing::discImage(960, 600, withGlare);
  // Flat saturation: the ball shading would leave its rim below full scale.
  for (int y = 390; y <= 450; ++y) {
    for (int x = 450; x <= 510; ++x) {
      if (std::hypot(x + 0.5 - 480, y + 0.5 - 420) <= 30) {
        std::uint8_t* p = image.at(x, y);
        p[0] = p[1] = p[2] = 255;
      }
    }
  }
  BodyDiagnostics diag;
  const auto found = detectBeadBodies(image, kDrum, o, ClassColours{}, &diag);
  EXPECT_EQ(diag.glareAreas, 1);
  EXPECT_GT(diag.glarePixels, 2700);
  expectAllFound(discs, found);
}

TEST(BeadBodies, AnEmptyDrumHasNoBeads) {
  const render::Image image = testing::discImage(960, 600, {}, {90, 90, 90});
  EXPECT_TRUE(detectBeadBodies(image, kDrum, paperScale(), ClassColours{}).empty());
}

TEST(BeadBodies, OptionsOutOfRangeNamed) {
  BodyOptions o = paperScale();
  o.bigRadius_px = o.smallRadius_px;
  try {
    checkBodyOptions(o);
    FAIL() << "accepted equal radii";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bigRadius_px"), std::string::npos) << e.what();
  }
  o = paperScale();
  o.minContrast = -1;
  EXPECT_THROW(checkBodyOptions(o), std::invalid_argument);
  o = paperScale();
  o.smallSizeFactor = 0.2;
  try {
    checkBodyOptions(o);
    FAIL() << "accepted smallSizeFactor 0.2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("smallSizeFactor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drumseg::imaging
