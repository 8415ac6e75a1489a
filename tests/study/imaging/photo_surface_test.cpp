// The free surface from a photo by the simulation's ruler with the front layer's airborne gap:
// detections forming a tilted lattice give the lattice's angle; one layer with a missed bead in
// every gap reads its top row; a rendered bed (render/photo.h) turned about the drum axis by a
// known angle reads as the ruler reads its own beads, within 0.5 deg.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "render/photo.h"
#include "study/imaging/body_reading.h"
#include "study/imaging/photo_surface.h"
#include "tests/study/imaging/test_beds.h"

namespace drumseg::imaging {
namespace {

TEST(PhotoSurface, LatticeOfDetectionsGivesItsAngle) {
  // Beads 1.8 mm apart on a square lattice turned by 20 deg, filling the drum below the line
  // through the centre: the surface line's angle is 20 deg.
  const DrumCircle drum{500, 500, 400};  // 0.05 m -> 8 px/mm
  const double a = 20 * std::numbers::pi / 180, s = 8000;
  std::vector<Detection> det;
  for (double u = -0.05; u <= 0.05; u += 1.8e-3) {
    for (double w = -0.05; w <= -0.9e-3; w += 1.8e-3) {
      const double x = std::cos(a) * u - std::sin(a) * w, y = std::sin(a) * u + std::cos(a) * w;
      if (std::hypot(x, y) > 0.05 - 0.9e-3) continue;
      Detection d;
      d.x_px = drum.centreX_px + x * s;
      d.y_px = drum.centreY_px - y * s;
      d.beadClass = BeadClass::Big;
      det.push_back(d);
    }
  }
  ImageMixingOptions m;
  m.drumRadius_m = 0.05;
  const analysis::ReposeResult r = photoFreeSurface(det, drum, m);
  EXPECT_NEAR(r.angle_deg, 20.0, 0.5);
  ASSERT_GT(r.profile_m.size(), 10u);
  // The profile's points: the lattice's top row (w = -0.9 mm) plus half a bead, 0 +- 1 mm.
  for (const Eigen::Vector2d& p : r.profile_m) {
    EXPECT_NEAR(-std::sin(a) * p.x() + std::cos(a) * p.y(), 0.0, 1e-3);
  }
}

// One visible layer with a missed bead in every gap: big beads 1.8 mm apart along the rows and
// 2.7 mm (1.8 + a small bead's 0.9) between rows, tops of the top row at y = 0, and four beads
// thrown 8 mm above it. The frame's airborne gap (2 mm) finds no dense chain in any column, so
// it gives no angle; the front layer's (two big diameters, 3.6 mm) reads the top row, flat,
// and skips the thrown beads (8 mm > 3.6 mm above the bed).
TEST(PhotoSurface, OneLayerWithMissedBeadsReadsItsTopRow) {
  const DrumCircle drum{500, 500, 400};  // 0.05 m -> 8 px/mm
  const double s = 8000;
  std::vector<Detection> det;
  std::vector<Eigen::Vector2d> xy;
  const auto add = [&](double x, double y) {
    Detection d;
    d.x_px = drum.centreX_px + x * s;
    d.y_px = drum.centreY_px - y * s;
    d.beadClass = BeadClass::Big;
    det.push_back(d);
    xy.emplace_back(x, y);
  };
  for (double x = -0.05; x <= 0.05; x += 1.8e-3) {
    for (double y = -0.9e-3; y >= -0.05; y -= 2.7e-3) {
      if (std::hypot(x, y) <= 0.05 - 0.9e-3) add(x, y);
    }
  }
  for (double x : {-0.02, -0.005, 0.01, 0.025}) add(x, 0.008);
  const std::vector<double> diameter(xy.size(), 1.8e-3);
  EXPECT_TRUE(std::isnan(analysis::reposeAngle(xy, diameter, 0.05, analysis::reposeParamsForDrum(0.05)).angle_deg));
  ImageMixingOptions m;
  m.drumRadius_m = 0.05;
  const analysis::ReposeResult r = photoFreeSurface(det, drum, m);
  EXPECT_NEAR(r.angle_deg, 0.0, 0.5);
  ASSERT_GT(r.profile_m.size(), 20u);
  for (const Eigen::Vector2d& p : r.profile_m) EXPECT_NEAR(p.y(), 0.0, 1e-3) << "at x = " << p.x();
}

// One layer of discs inserted at random below y = -4 mm: its surface is the flat fill line,
// rough on the scale of a column. The front layer's ruler on the rendered discs reads it at
// 0.18 deg (the frame's 2 mm gap, made for a whole drum's depth of beads, takes some of this
// single layer's top discs as airborne and reads 2.7 deg). Turning the bed by theta about the
// axis turns that line by theta exactly (the ruler iterates its columns into the surface's
// frame). So: the ruler on the discs within 0.5 deg of the fill line, the photo's angle within
// 0.5 deg of it, at 0 and at 25 deg, and the two photos' angles 25 +- 0.5 deg apart.
TEST(PhotoSurface, RenderedTurnedBedWithinHalfADegree) {
  testing::TestBedOptions bo;
  bo.drumRadius_m = 0.03;
  bo.fillTop_m = -0.004;
  bo.frontAttempts = 30000;
  bo.backAttempts = 0;
  const testing::TestBed bed = testing::makeTestBed(bo);
  double photoAngle[2] = {0, 0};
  const double turns[2] = {0.0, 25.0};
  for (int k = 0; k < 2; ++k) {
    const double a = turns[k] * std::numbers::pi / 180;
    std::vector<Eigen::Vector3d> p;
    std::vector<Eigen::Vector2d> xy;
    std::vector<double> radius;
    for (std::size_t i = 0; i < bed.position_m.size(); ++i) {
      const Eigen::Vector3d& q = bed.position_m[i];
      p.emplace_back(std::cos(a) * q.x() - std::sin(a) * q.y(), std::sin(a) * q.x() + std::cos(a) * q.y(), q.z());
      xy.emplace_back(p.back().x(), p.back().y());
      radius.push_back(0.5 * bed.diameter_m[i]);
    }
    render::PhotoOptions o;
    o.width_px = 576;
    o.height_px = 360;  // 0.48 x 360 = 172.8 px for 30 mm: 5.76 px/mm
    const render::Image picture = render::renderPhoto(p, radius, bed.isSmall, 0.03, 0.005, o);
    const DrumCircle drum{288, 180, 172.8};
    const BodyReading reading = readBeadBodies(picture, drum, 0.03, 1.8e-3, 0.85e-3, 150);
    ImageMixingOptions m;
    m.drumRadius_m = 0.03;
    const analysis::ReposeResult r = photoFreeSurface(reading.detections, drum, m);
    const analysis::ReposeResult truth =
        analysis::reposeAngle(xy, bed.diameter_m, 0.03, analysis::reposeParamsForFrontLayer(0.03, 1.8e-3));
    EXPECT_NEAR(r.angle_deg, truth.angle_deg, 0.5) << "turned by " << turns[k] << " deg";
    EXPECT_NEAR(truth.angle_deg, turns[k], 0.5) << "turned by " << turns[k] << " deg";
    photoAngle[k] = r.angle_deg;
  }
  EXPECT_NEAR(photoAngle[1] - photoAngle[0], 25.0, 0.5);
}

TEST(PhotoSurface, NoBedNoAngle) {
  ImageMixingOptions m;
  m.drumRadius_m = 0.05;
  EXPECT_TRUE(std::isnan(photoFreeSurface({}, DrumCircle{500, 500, 400}, m).angle_deg));
}

}  // namespace
}  // namespace drumseg::imaging
