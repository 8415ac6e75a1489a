// study/imaging/bright_spots: detection on hand-made gray images (known areas, positions and
// connectivity), the drum mask, pixel -> metre conversion, calibration and drum detection on
// renders, and the errors.
#include "study/imaging/bright_spots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "render/photo.h"
#include "tests/study/imaging/test_beds.h"

namespace {

using namespace drumseg;
using imaging::BeadClass;
using imaging::Detection;
using imaging::DrumCircle;
using imaging::GrayImage;

GrayImage blank(int w, int h, std::uint8_t value = 20) {
  GrayImage g;
  g.width = w;
  g.height = h;
  g.pixels.assign(static_cast<std::size_t>(w) * h, value);
  return g;
}

void set(GrayImage& g, int x, int y, std::uint8_t v) {
  g.pixels[static_cast<std::size_t>(y) * g.width + x] = v;
}

// A filled square of side s with its upper-left pixel at (x0, y0), all at `v`.
void square(GrayImage& g, int x0, int y0, int s, std::uint8_t v) {
  for (int y = y0; y < y0 + s; ++y) {
    for (int x = x0; x < x0 + s; ++x) set(g, x, y, v);
  }
}

std::string invalidMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(BrightSpots, GrayIsBt601Luma) {
  render::Image rgb(3, 1, 3);
  const std::uint8_t values[9] = {255, 0, 0, 0, 255, 0, 212, 175, 55};
  std::copy(values, values + 9, rgb.pixels.begin());
  const GrayImage g = imaging::toGray(rgb);
  EXPECT_EQ(g.at(0, 0), 76);   // 0.299 * 255 = 76.2
  EXPECT_EQ(g.at(1, 0), 150);  // 0.587 * 255 = 149.7
  EXPECT_EQ(g.at(2, 0), 172);  // 63.39 + 102.73 + 6.27 = 172.4
}

TEST(BrightSpots, AreasClassifiedAndLocatedAtTheBrightestPixel) {
  GrayImage g = blank(200, 200);
  const DrumCircle drum{100, 100, 95};
  square(g, 40, 40, 4, 230);  // 16 px: big
  set(g, 42, 41, 250);        // its brightest pixel
  square(g, 120, 60, 2, 230); // 4 px: small, peak shared by 4 pixels -> their centroid
  set(g, 70, 130, 240);       // 1 px: small at the default noise floor of 1
  // Two pixels touching only at a corner are one area under 8-connectivity.
  set(g, 150, 100, 235);
  set(g, 151, 101, 235);
  square(g, 100, 150, 3, 200);  // below the threshold: not bright
  imaging::SpotOptions o;       // threshold 215, small >= 1, big >= 9
  const std::vector<Detection> d = imaging::detectBrightSpots(g, drum, o);
  ASSERT_EQ(d.size(), 4u);
  // Raster order of the first pixel of each area.
  EXPECT_EQ(d[0].area_px, 16);
  EXPECT_EQ(d[0].beadClass, BeadClass::Big);
  EXPECT_DOUBLE_EQ(d[0].x_px, 42.5);
  EXPECT_DOUBLE_EQ(d[0].y_px, 41.5);
  EXPECT_EQ(d[0].peakGray, 250);
  EXPECT_EQ(d[1].area_px, 4);
  EXPECT_EQ(d[1].beadClass, BeadClass::Small);
  EXPECT_DOUBLE_EQ(d[1].x_px, 121.0);
  EXPECT_DOUBLE_EQ(d[1].y_px, 61.0);
  EXPECT_EQ(d[2].area_px, 2);  // the diagonal pair
  EXPECT_DOUBLE_EQ(d[2].x_px, 151.0);
  EXPECT_EQ(d[3].area_px, 1);
  // A noise floor of 2 px drops the single pixel; a big boundary of 17 makes the 16 px small.
  o.smallMinArea_px = 2;
  o.bigMinArea_px = 17;
  const std::vector<Detection> d2 = imaging::detectBrightSpots(g, drum, o);
  ASSERT_EQ(d2.size(), 3u);
  EXPECT_EQ(d2[0].beadClass, BeadClass::Small);
  // A max area below 16 rejects the big one.
  o.bigMinArea_px = 9;
  o.maxArea_px = 10;
  EXPECT_EQ(imaging::detectBrightSpots(g, drum, o).size(), 2u);
}

TEST(BrightSpots, MaskDropsEverythingOutsideTheDrum) {
  GrayImage g = blank(200, 200);
  square(g, 5, 5, 4, 255);      // in a corner, outside the circle
  square(g, 194, 98, 4, 255);   // inside the circle but within the 2 px margin of its edge
  square(g, 98, 98, 4, 255);    // centre
  const auto d = imaging::detectBrightSpots(g, DrumCircle{100, 100, 95}, {});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_DOUBLE_EQ(d[0].x_px, 100.0);  // centroid of the pixel centres 98.5 ... 101.5
}

TEST(BrightSpots, PixelsToMetresFlipTheYAxis) {
  const DrumCircle drum{960, 600, 576};
  const double s = 576 / 0.1;  // px per metre
  std::vector<Detection> d(2);
  d[0].x_px = 960 + 0.05 * s;
  d[0].y_px = 600 - 0.03 * s;  // above the centre in the picture -> y > 0
  d[1].x_px = 960 - 0.02 * s;
  d[1].y_px = 600 + 0.07 * s;
  const auto xy = imaging::detectionsToMetres(d, drum, 0.1);
  EXPECT_NEAR(xy[0].x(), 0.05, 1e-12);
  EXPECT_NEAR(xy[0].y(), 0.03, 1e-12);
  EXPECT_NEAR(xy[1].x(), -0.02, 1e-12);
  EXPECT_NEAR(xy[1].y(), -0.07, 1e-12);
}

TEST(BrightSpots, DrumCircleOutsideTheImageIsAClearError) {
  const std::string msg = invalidMessage(
      [] { imaging::checkDrumCircle(DrumCircle{960, 600, 700}, 1920, 1200, "photo.png"); });
  EXPECT_NE(msg.find("photo.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("radius 700"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the 1920x1200"), std::string::npos) << msg;
  EXPECT_NE(invalidMessage([] {
              imaging::checkDrumCircle(DrumCircle{10, 10, -1}, 100, 100, "a.png");
            }).find("must be > 0"),
            std::string::npos);
  EXPECT_THROW(imaging::detectBrightSpots(blank(100, 100), DrumCircle{50, 50, 60}, {}),
               std::invalid_argument);
  imaging::SpotOptions bad;
  bad.bigMinArea_px = 1;
  EXPECT_NE(invalidMessage([&] {
              imaging::detectBrightSpots(blank(100, 100), DrumCircle{50, 50, 40}, bad);
            }).find("need 1 <= small < big"),
            std::string::npos);
}

// A render of the reduced test bed (a 200 mm drum at 1920x1200, as the paper).
struct RenderedBed {
  imaging::testing::TestBed bed;
  render::PhotoOptions options;
  render::PhotoFrame frame;
  render::Image photo;
};

const RenderedBed& renderedBed() {
  static const RenderedBed r = [] {
    RenderedBed out;
    out.bed = imaging::testing::makeTestBed();
    std::vector<double> radius;
    for (double d : out.bed.diameter_m) radius.push_back(0.5 * d);
    out.frame = render::photoFrame(out.options, out.bed.drumRadius_m);
    out.photo = render::renderPhoto(out.bed.position_m, radius, out.bed.isSmall,
                                    out.bed.drumRadius_m, 0.5 * out.bed.drumLength_m,
                                    out.options);
    return out;
  }();
  return r;
}

TEST(BrightSpots, DetectsTheDrumFromItsRim) {
  const RenderedBed& r = renderedBed();
  const DrumCircle drum = imaging::detectDrum(imaging::toGray(r.photo), "render");
  EXPECT_NEAR(drum.centreX_px, r.frame.centreX_px, 1.0);
  EXPECT_NEAR(drum.centreY_px, r.frame.centreY_px, 1.0);
  EXPECT_NEAR(drum.radius_px, r.frame.drumRadius_px, 0.01 * r.frame.drumRadius_px);
  // A blank picture has no rim.
  EXPECT_NE(invalidMessage([] { imaging::detectDrum(blank(300, 200), "flat.png"); })
                .find("flat.png: cannot find the drum rim"),
            std::string::npos);
}

// A drum drawn by pixel centres: background 14, back plate 30 inside radius rIn, rim 100 from
// rIn to rOut, and a bright bed (150) inside the drum below y = cy - bedTop (y down).
GrayImage drawnDrum(int w, int h, double cx, double cy, double rIn, double rOut, double bedTop) {
  GrayImage g = blank(w, h, 14);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d < rIn) set(g, x, y, y + 0.5 > cy - bedTop ? 150 : 30);
      else if (d < rOut) set(g, x, y, 100);
    }
  }
  return g;
}

// The rim wider than the margin leaves the frame at the top and the bottom (as in the ci
// study's render): the inner edge is still seen; the old finder fitted the outer edge (90 px)
// and, with no upper-half rim width to measure, returned it.
TEST(BrightSpots, FindsTheDrumFromTheRimsInnerEdgeWhereTheRimLeavesTheFrame) {
  const GrayImage g = drawnDrum(200, 150, 100, 75, 70, 90, 0.0);
  const DrumCircle drum = imaging::detectDrum(g, "cut_rim");
  EXPECT_NEAR(drum.centreX_px, 100.0, 0.5);
  EXPECT_NEAR(drum.centreY_px, 75.0, 0.5);
  EXPECT_NEAR(drum.radius_px, 70.0, 0.7);
}

// A bed up to half a radius above the centre hides the inner edge over 240 degrees: the radius
// comes from the 120 degrees left, around the outer edge's centre.
TEST(BrightSpots, FindsTheRadiusFromAShortArcOfTheInnerEdge) {
  const GrayImage g = drawnDrum(240, 220, 120, 110, 80, 95, 40.0);
  const DrumCircle drum = imaging::detectDrum(g, "full_drum");
  EXPECT_NEAR(drum.centreX_px, 120.0, 0.5);
  EXPECT_NEAR(drum.centreY_px, 110.0, 0.5);
  EXPECT_NEAR(drum.radius_px, 80.0, 0.7);
}

// A bed up to 0.9 radius above the centre leaves 52 degrees of the inner edge: too little, so
// the outer edge minus the rim's width (15 px, from the upper rays) is used.
TEST(BrightSpots, FallsBackOnTheOuterEdgeWhenTheInnerEdgeIsHidden) {
  const GrayImage g = drawnDrum(240, 220, 120, 110, 80, 95, 72.0);
  const DrumCircle drum = imaging::detectDrum(g, "fuller_drum");
  EXPECT_NEAR(drum.centreX_px, 120.0, 0.5);
  EXPECT_NEAR(drum.centreY_px, 110.0, 0.5);
  EXPECT_NEAR(drum.radius_px, 80.0, 0.7);
}

TEST(BrightSpots, CalibrationOnA150PxWindowSeparatesTheTwoSizes) {
  const RenderedBed& r = renderedBed();
  const GrayImage gray = imaging::toGray(r.photo);
  const DrumCircle drum{r.frame.centreX_px, r.frame.centreY_px, r.frame.drumRadius_px};
  // A window on the bed, 40 mm below and 20 mm right of the centre.
  const int x0 = static_cast<int>(r.frame.toPxX(0.02)) - 75;
  const int y0 = static_cast<int>(r.frame.toPxY(-0.04)) - 75;
  const imaging::Calibration cal = imaging::calibrateSpots(gray, drum, x0, y0, 150);
  // The highlight sits between the brightest bead body (gold, luma ~172) and saturation.
  EXPECT_GT(cal.options.threshold, 172);
  EXPECT_LT(cal.options.threshold, 250);
  // The boundary lies between the two cluster means, which are about 4x apart (16 vs 4 px).
  EXPECT_GT(cal.options.bigMinArea_px, cal.smallMeanArea_px);
  EXPECT_LE(cal.options.bigMinArea_px, cal.bigMeanArea_px);
  EXPECT_GT(cal.bigMeanArea_px / cal.smallMeanArea_px, 3.0);
  EXPECT_GT(cal.areasSeen, 100);
  // The empty upper half of the drum has no bright areas to calibrate on.
  const int ex = static_cast<int>(r.frame.toPxX(0.0)) - 75;
  const int ey = static_cast<int>(r.frame.toPxY(0.05)) - 75;
  EXPECT_NE(invalidMessage([&] { imaging::calibrateSpots(gray, drum, ex, ey, 150); })
                .find("bright areas at the calibrated threshold"),
            std::string::npos);
  EXPECT_NE(invalidMessage([&] { imaging::calibrateSpots(gray, drum, 1850, 10, 150); })
                .find("must have size >= 16 and lie inside"),
            std::string::npos);
}

}  // namespace
