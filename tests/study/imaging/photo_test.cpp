// render/photo: the photo-like renderer, checked by pixel statistics: highlight areas of the
// paper's size (16 px big, 4 px small at 1920x1200), bead colours, painter's order, the
// illumination gradient and noise level against their closed forms, determinism, speed.
#include "render/photo.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "study/imaging/bright_spots.h"
#include "tests/study/imaging/test_beds.h"

namespace {

using namespace drumseg;

// Mean bright area (threshold 215) of isolated beads of one diameter at random sub-pixel
// positions, in the default 200 mm drum at 1920x1200.
double meanHighlightArea(double diameter_m, int* found) {
  std::vector<Eigen::Vector3d> pos;
  std::vector<double> radius;
  std::vector<std::uint8_t> small;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.5e-3, 0.5e-3);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      pos.emplace_back(-0.06 + 0.01 * i + jitter(rng), -0.06 + 0.01 * j + jitter(rng),
                       0.005 - 0.5 * diameter_m);
      radius.push_back(0.5 * diameter_m);
      small.push_back(diameter_m < 1.2e-3);
    }
  }
  const render::Image photo = render::renderPhoto(pos, radius, small, 0.1, 0.005);
  const render::PhotoFrame frame = render::photoFrame({}, 0.1);
  const auto d = imaging::detectBrightSpots(
      imaging::toGray(photo), {frame.centreX_px, frame.centreY_px, frame.drumRadius_px}, {});
  double sum = 0;
  for (const auto& x : d) sum += x.area_px;
  *found = static_cast<int>(d.size());
  return d.empty() ? 0.0 : sum / d.size();
}

TEST(Photo, HighlightAreasMatchThePaper) {
  int nBig = 0, nSmall = 0;
  const double big = meanHighlightArea(1.8e-3, &nBig);
  const double small = meanHighlightArea(0.85e-3, &nSmall);
  std::printf("mean highlight area: big (1.8 mm) %.2f px, small (0.85 mm) %.2f px\n", big, small);
  EXPECT_EQ(nBig, 144);  // one bright area per bead
  EXPECT_EQ(nSmall, 144);
  EXPECT_NEAR(big, 16.0, 2.5);   // paper, step 4: about 16 px
  EXPECT_NEAR(small, 4.0, 1.0);  // about 4 px
}

TEST(Photo, BeadColoursAndPaintersOrder) {
  // A big bead at the front plate, a small bead behind it at the same (x, y) but shifted right
  // by half its radius, and a lone small bead.
  const double plate = 0.005;
  std::vector<Eigen::Vector3d> pos = {{0.0, -0.05, plate - 0.9e-3},
                                      {0.5e-3, -0.05, plate - 0.9e-3 - 2e-3},
                                      {0.03, -0.05, plate - 0.425e-3}};
  std::vector<double> radius = {0.9e-3, 0.425e-3, 0.425e-3};
  std::vector<std::uint8_t> small = {0, 1, 1};
  render::PhotoOptions o;
  o.colourJitter = 0;
  const render::Image photo = render::renderPhoto(pos, radius, small, 0.1, plate, o);
  const render::PhotoFrame f = render::photoFrame(o, 0.1);
  // Lower part of the big bead (away from the highlight): golden, R > G > B, G/R near 175/212.
  const auto* gold = photo.at(static_cast<int>(f.toPxX(0.0)), static_cast<int>(f.toPxY(-0.0505)));
  EXPECT_GT(gold[0], gold[1]);
  EXPECT_GT(gold[1], gold[2]);
  EXPECT_NEAR(static_cast<double>(gold[1]) / gold[0], 175.0 / 212.0, 0.06);
  // The small bead behind is hidden at the big bead's centre: still golden there.
  const auto* centre = photo.at(static_cast<int>(f.toPxX(0.5e-3)), static_cast<int>(f.toPxY(-0.0503)));
  EXPECT_GT(centre[1], centre[2]) << "the nearer (golden) bead must cover the one behind";
  // The lone small bead, lower part: mauve, R > B > G.
  const auto* mauve = photo.at(static_cast<int>(f.toPxX(0.03)), static_cast<int>(f.toPxY(-0.0502)));
  EXPECT_GT(mauve[0], mauve[2]);
  EXPECT_GT(mauve[2], mauve[1]);
  // Outside the drum: the dark background.
  EXPECT_LT(photo.at(5, 5)[0], 30);
}

TEST(Photo, IlluminationGradientAndNoiseFollowTheirDefinitions) {
  render::PhotoOptions o;
  o.width_px = 400;
  o.height_px = 300;
  o.psfSigma_px = 0;
  o.illuminationGradient = 0.5;
  const render::Image lit = render::renderPhoto({}, {}, {}, 0.1, 0.005, o);
  // Back plate (32, 33, 36) times 1 + g (0.5 - y / H) at two rows of the drum's inside.
  const int x = 200, yTop = 40, yBottom = 260;
  const double top = 1 + 0.5 * (0.5 - (yTop + 0.5) / 300.0);
  const double bottom = 1 + 0.5 * (0.5 - (yBottom + 0.5) / 300.0);
  EXPECT_NEAR(lit.at(x, yTop)[2], 36 * top, 0.51);
  EXPECT_NEAR(lit.at(x, yBottom)[2], 36 * bottom, 0.51);

  o.illuminationGradient = 0;
  o.noiseSigma = 6.0;
  const render::Image noisy = render::renderPhoto({}, {}, {}, 0.1, 0.005, o);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int yy = 100; yy < 200; ++yy) {
    for (int xx = 150; xx < 250; ++xx) {
      const double v = noisy.at(xx, yy)[0] - 32.0;
      sum += v;
      sum2 += v * v;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  // Rounding to integers adds 1/12 gray level^2 of variance.
  EXPECT_NEAR(sd, std::sqrt(36.0 + 1.0 / 12.0), 0.15);
  // Same seed, same picture; another seed, another noise.
  EXPECT_EQ(render::renderPhoto({}, {}, {}, 0.1, 0.005, o).pixels, noisy.pixels);
  o.seed = 2;
  EXPECT_NE(render::renderPhoto({}, {}, {}, 0.1, 0.005, o).pixels, noisy.pixels);
}

TEST(Photo, FullFrameOfADenseBedRendersInAboutASecond) {
  const auto bed = imaging::testing::makeTestBed();
  std::vector<double> radius;
  for (double d : bed.diameter_m) radius.push_back(0.5 * d);
  const auto t0 = std::chrono::steady_clock::now();
  const render::Image photo =
      render::renderPhoto(bed.position_m, radius, bed.isSmall, bed.drumRadius_m, 0.005);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("render of %zu beads at 1920x1200: %.3f s\n", radius.size(), s);
  EXPECT_EQ(photo.width, 1920);
  EXPECT_EQ(photo.height, 1200);
  EXPECT_EQ(photo.channels, 3);
  EXPECT_LT(s, 10.0);  // ~0.3 s on the 2-core build machine; generous for a loaded one
}

TEST(Photo, BadArgumentsAreNamed) {
  render::PhotoOptions o;
  o.drumRadius_px = 700;  // a 1400 px circle in a 1200 px high picture
  try {
    render::renderPhoto({}, {}, {}, 0.1, 0.005, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not inside the 1920x1200 picture"),
              std::string::npos)
        << e.what();
  }
  std::vector<Eigen::Vector3d> pos(2);
  std::vector<double> radius(1, 1e-3);
  std::vector<std::uint8_t> small(2, 0);
  EXPECT_THROW(render::renderPhoto(pos, radius, small, 0.1, 0.005), std::invalid_argument);
  EXPECT_THROW(render::renderPhoto({}, {}, {}, -0.1, 0.005), std::invalid_argument);
}

}  // namespace
