#include "study/analysis/regime_measure.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/study/analysis/scenes.h"

namespace drumseg::analysis {
namespace {

using test::kPi;
constexpr double kR = 0.02;                        // reduced-study drum radius, m
constexpr double kOmega = 10.0 * 2.0 * kPi / 60.0;  // 10 rpm, counter-clockwise seen from +z

struct Scene {
  std::vector<Eigen::Vector3d> pos, vel;
  std::vector<double> d;
  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double diameter) {
    pos.push_back(p);
    vel.push_back(v);
    d.push_back(diameter);
  }
  // With the repose columns that study/analysis_steps/analyze.cpp uses (R / 25, within [1, 4] mm).
  RegimeFrame measure(double R = kR, double omega = kOmega) const {
    RegimeMeasureParams params;
    params.repose.binWidth_m = std::clamp(R / 25.0, 1e-3, 4e-3);
    return measureRegimeFrame(pos, vel, d, R, omega, params);
  }
};

// The drum's solid-body velocity at p: omega ez x r (DESIGN.md: counter-clockwise from +z).
Eigen::Vector3d solidBody(const Eigen::Vector3d& p, double omega = kOmega) {
  return {-omega * p.y(), omega * p.x(), 0.0};
}

double rad(double deg) { return deg * kPi / 180.0; }

// A dense bed: triangular lattice of touching beads (spacing d) in x-y, two layers in z, inside
// the drum and below the surface y = surface(x), each centre jittered by up to 0.05 d (so no
// two frames are alike; a gap of one diameter can never open in it). Solid-body velocities.
Scene latticeBed(double R, double d, const std::function<double(double)>& surface,
                 std::uint64_t seed) {
  Scene s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05 * d, 0.05 * d);
  const double dy = d * std::sqrt(3.0) / 2.0;
  for (int j = -static_cast<int>(R / dy) - 1; j * dy < R; ++j)
    for (int i = -static_cast<int>(R / d) - 1; i * d < R; ++i)
      for (int k = 0; k < 2; ++k) {
        const double x = i * d + ((j & 1) ? 0.5 * d : 0.0), y = j * dy;
        if (std::hypot(x, y) > R - 0.6 * d || y + 0.5 * d > surface(x)) continue;
        const Eigen::Vector3d p(x + jitter(rng), y + jitter(rng), (k - 0.5) * d);
        s.add(p, solidBody(p), d);
      }
  return s;
}

std::function<double(double)> flat(double angle_deg) {
  return [t = std::tan(rad(angle_deg))](double x) { return t * x; };
}

// Beads whose top lies within `depth` of the line y = tan(angle) x get, on top of the drum's
// motion, `speed` down the slope (towards -x): a flowing layer.
void addFlowingLayer(Scene& s, double angle_deg, double depth, double speed) {
  const double c = std::cos(rad(angle_deg)), sn = std::sin(rad(angle_deg));
  for (std::size_t p = 0; p < s.pos.size(); ++p) {
    const double below = -(-sn * s.pos[p].x() + c * s.pos[p].y()) - 0.5 * s.d[p];
    if (below < depth) s.vel[p] += Eigen::Vector3d(-c * speed, -sn * speed, 0.0);
  }
}

std::vector<RegimeFrame> measureFrames(const std::vector<Scene>& scenes, double R = kR) {
  std::vector<RegimeFrame> f;
  for (const Scene& s : scenes) f.push_back(s.measure(R));
  return f;
}

// --- the five regimes on unambiguous frames ------------------------------------------------

TEST(RegimeMeasure, BedAtRestInTheDrumIsSlumping) {
  std::vector<Scene> frames;
  for (int i = 0; i < 8; ++i) frames.push_back(latticeBed(kR, 1e-3, flat(30), 10 + i));
  const RegimeFrame f = frames[0].measure();
  EXPECT_EQ(f.airborne, 0.0);  // every bead touches a neighbour (gap <= 0.1 d < one d)
  EXPECT_EQ(f.flowing, 0.0);   // exactly solid-body motion
  EXPECT_EQ(f.carried, 0.0);   // the bed lies on the +x side, below the line through the axis
  EXPECT_NEAR(f.thirdAngle_deg[1], 30.0, 2.0);
  const RegimeResult r = classifyRegime(measureFrames(frames), kOmega);
  EXPECT_EQ(r.regime, "slumping");
  EXPECT_EQ(r.restFraction, 1.0);
  EXPECT_LT(r.bend_deg, 5.0);  // a flat surface is not read as curved
}

TEST(RegimeMeasure, LayerSlidingDownAFlatSurfaceIsRolling) {
  // Paper's drum scaled down: the flat surface is resolved flat, rolling. A very small drum
  // (R = 10 mm, 2 mm beads: only ~3 surface beads per third of the chord) cannot resolve its
  // shape (bend 5.9 +- 8.2 deg): "rolling or cascading". In both the continuous layer keeps
  // every frame flowing.
  for (const auto& [R, d] : {std::pair{kR, 1e-3}, std::pair{0.01, 2e-3}}) {
    std::vector<Scene> frames;
    for (int i = 0; i < 12; ++i) {
      frames.push_back(latticeBed(R, d, flat(32), 20 + i));
      addFlowingLayer(frames.back(), 32, 3 * d, 5 * kOmega * R);
    }
    const RegimeFrame f = frames[0].measure(R);
    EXPECT_GT(f.flowing, 0.05) << R;
    EXPECT_EQ(f.airborne, 0.0) << R;
    const RegimeResult r = classifyRegime(measureFrames(frames, R), kOmega);
    EXPECT_EQ(r.regime, R == kR ? "rolling" : "rolling or cascading")
        << R << ": bend " << r.bend_deg << " +- " << r.bendNoise_deg;
    EXPECT_EQ(r.restFraction, 0.0) << R;
  }
}

// Piecewise-linear surface through the origin: angle `ends` for |x| > a, `middle` in between.
std::function<double(double)> sShape(double ends_deg, double middle_deg, double a) {
  const double te = std::tan(rad(ends_deg)), tm = std::tan(rad(middle_deg));
  return [=](double x) {
    if (std::abs(x) <= a) return tm * x;
    return (x > 0 ? 1 : -1) * (tm * a + te * (std::abs(x) - a));
  };
}

TEST(RegimeMeasure, SShapedSurfaceIsCascading) {
  std::vector<Scene> frames;
  for (int i = 0; i < 12; ++i) {
    frames.push_back(latticeBed(kR, 1e-3, sShape(20, 55, 0.3 * kR), 40 + i));
    addFlowingLayer(frames.back(), 35, 3e-3, 5 * kOmega * kR);
  }
  const RegimeResult r = classifyRegime(measureFrames(frames), kOmega);
  EXPECT_EQ(r.regime, "cascading");
  EXPECT_GT(r.bend_deg, 15.0);  // 35 deg between middle and ends, diluted by the fits' extent
  EXPECT_GT(r.thirdAngle_deg[1], r.thirdAngle_deg[0] + 10);  // the middle is the steep part
  EXPECT_GT(r.thirdAngle_deg[1], r.thirdAngle_deg[2] + 10);
}

// Beads on a square grid of pitch 3 d in the empty part of the drum, more than 2 d clear of the
// surface y = tan(angle) x and of the wall: each one is at least 2 d from anything.
void addFlyingBeads(Scene& s, double R, double d, double angle_deg, int count) {
  const double t = std::tan(rad(angle_deg)), c = std::cos(rad(angle_deg));
  int added = 0;
  for (double y = R; y > -R && added < count; y -= 3 * d)
    for (double x = -R; x < R && added < count; x += 3 * d) {
      if (std::hypot(x, y) > R - 2.5 * d || (y - t * x) * c < 3 * d) continue;
      const Eigen::Vector3d p(x, y, 0.0);
      s.add(p, solidBody(p) + Eigen::Vector3d(0.3, -0.5, 0), d);
      ++added;
    }
  ASSERT_EQ(added, count);
}

TEST(RegimeMeasure, BeadsThrownClearOfTheBedAreCataracting) {
  std::vector<Scene> frames;
  double expected = 0;  // closed form: mean over the frames of flying / all
  for (int i = 0; i < 12; ++i) {
    frames.push_back(latticeBed(kR, 1e-3, flat(40), 60 + i));
    addFlowingLayer(frames.back(), 40, 3e-3, 5 * kOmega * kR);
    const int bed = static_cast<int>(frames.back().pos.size());
    const int flying = bed * 3 / 100;  // 3 % of the bed in flight
    addFlyingBeads(frames.back(), kR, 1e-3, 40, flying);
    expected += static_cast<double>(flying) / (bed + flying) / 12;
  }
  const RegimeResult r = classifyRegime(measureFrames(frames), kOmega);
  EXPECT_EQ(r.regime, "cataracting");
  EXPECT_NEAR(r.airborne, expected, 1e-15);
}

// An annulus of touching beads R - 4 d <= r <= R - d/2 turning with the drum.
Scene annulus(double R, double d, double omega) {
  Scene all = latticeBed(R, d, [](double) { return 1e9; }, 77);
  Scene s;
  for (std::size_t p = 0; p < all.pos.size(); ++p) {
    if (all.pos[p].head<2>().norm() < R - 4 * d) continue;
    s.add(all.pos[p], solidBody(all.pos[p], omega), d);
  }
  return s;
}

TEST(RegimeMeasure, AnnulusCarriedByTheWallIsCentrifuging) {
  const Scene ring = annulus(kR, 1e-3, kOmega);
  const RegimeFrame f = ring.measure();
  // Closed form: carried = the beads past the top (x < 0, y > 0) over all beads.
  int past = 0;
  for (const auto& p : ring.pos) past += (p.x() < 0 && p.y() > 0) ? 1 : 0;
  EXPECT_DOUBLE_EQ(f.carried, static_cast<double>(past) / ring.pos.size());
  EXPECT_NEAR(f.carried, 0.25, 0.02);  // a quarter of a ring, within the lattice's granularity
  EXPECT_EQ(f.flowing, 0.0);
  const std::vector<RegimeFrame> frames(6, f);
  EXPECT_EQ(classifyRegime(frames, kOmega).regime, "centrifuging");
}

// --- each per-frame measure against its closed form ----------------------------------------

TEST(RegimeMeasure, AirborneIsTheShareOfIsolatedBeads) {
  Scene s = latticeBed(kR, 1e-3, flat(30), 3);
  const std::size_t bed = s.pos.size();
  addFlyingBeads(s, kR, 1e-3, 30, 17);
  EXPECT_DOUBLE_EQ(s.measure().airborne, 17.0 / (bed + 17));

  // The gap (default: the smallest diameter, 1 mm): a bead 0.9 mm clear of a lone bead is not
  // airborne, nor is that one; 1.1 mm clear both are.
  auto pair = [](double gap) {
    Scene t;
    t.add({0, 0, 0}, solidBody({0, 0, 0}), 1e-3);
    t.add({1e-3 + gap, 0, 0}, solidBody({1e-3 + gap, 0, 0}), 1e-3);
    return t.measure().airborne;
  };
  EXPECT_EQ(pair(0.9e-3), 0.0);
  EXPECT_EQ(pair(1.1e-3), 1.0);
  // The cylinder wall counts, a faceplate does not (only the wall is known to the measure).
  Scene w;
  w.add({kR - 0.5e-3 - 0.9e-3, 0, 0}, {0, 0, 0}, 1e-3);  // 0.9 mm from the wall
  w.add({0, 0, 0.004}, {0, 0, 0}, 1e-3);                  // far from all, at any z
  EXPECT_DOUBLE_EQ(w.measure().airborne, 0.5);

  // The cell list finds what a brute-force search finds, in a loose gas of mixed sizes.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-kR, kR), z(-2e-3, 2e-3), dd(0.8e-3, 2e-3);
  Scene gas;
  while (gas.pos.size() < 250) {
    const Eigen::Vector3d p(u(rng), u(rng), z(rng));
    if (p.head<2>().norm() < kR - 1e-3) gas.add(p, solidBody(p), dd(rng));
  }
  double gap = 1e9;
  for (double d : gas.d) gap = std::min(gap, d);
  int isolated = 0;
  for (std::size_t p = 0; p < gas.pos.size(); ++p) {
    bool clear = kR - gas.pos[p].head<2>().norm() - 0.5 * gas.d[p] >= gap;
    for (std::size_t q = 0; q < gas.pos.size() && clear; ++q)
      if (q != p && (gas.pos[p] - gas.pos[q]).norm() < 0.5 * (gas.d[p] + gas.d[q]) + gap)
        clear = false;
    isolated += clear ? 1 : 0;
  }
  EXPECT_GT(isolated, 25);  // the check is not vacuous either way
  EXPECT_LT(isolated, 225);
  EXPECT_DOUBLE_EQ(gas.measure().airborne, static_cast<double>(isolated) / gas.pos.size());
}

TEST(RegimeMeasure, FlowingIsRelativeToTheDrumTurningCounterClockwise) {
  // Beads at r > R/2: turning with the drum (omega ez x r) nothing flows; turning the other way
  // each moves 2 omega r > omega R relative to the drum, so all flow.
  Scene ring = annulus(kR, 1e-3, kOmega);
  EXPECT_EQ(ring.measure().flowing, 0.0);
  Scene reverse = annulus(kR, 1e-3, -kOmega);
  EXPECT_EQ(reverse.measure().flowing, 1.0);
  EXPECT_EQ(reverse.measure().carried, 0.0);  // nothing co-rotates
  // The threshold is the wall speed omega R (here above the floor 0.1 sqrt(g d) = 9.9 mm/s):
  // exactly k beads given 1.5 vFlow flow.
  const RegimeFrame f0 = ring.measure();
  EXPECT_DOUBLE_EQ(f0.flowSpeed_mps, kOmega * kR);
  for (int p = 0; p < 40; ++p) ring.vel[p * 7] += Eigen::Vector3d(0, 0, 1.5 * f0.flowSpeed_mps);
  EXPECT_DOUBLE_EQ(ring.measure().flowing, 40.0 / ring.pos.size());
  // A very slow drum uses the floor: 0.1 sqrt(g d).
  EXPECT_DOUBLE_EQ(ring.measure(kR, 0.01).flowSpeed_mps, 0.1 * std::sqrt(9.81 * 1e-3));
}

TEST(RegimeMeasure, TwoStraightSegmentsGiveTheirAngleDifference) {
  // Surface y = tan(a) x for x < 0 and tan(b) x for x > 0, made of vertical stacks of touching
  // beads every d/2 whose top beads' tops lie exactly on it: every surface point is on a
  // segment, the kink falls in the middle third, so the lower and upper thirds' fits return a
  // and b up to rounding (1e-9 deg) and the bend is b - a.
  const double d = 0.5e-3, a = 20, b = 40;
  Scene s;
  for (double x = -kR; x <= kR; x += 0.5 * d) {
    const double top = std::tan(rad(x < 0 ? a : b)) * x;
    for (double y = top - 0.5 * d; y > -kR; y -= d) {
      const Eigen::Vector3d p(x, y, 0);
      if (p.norm() <= kR - 0.5 * d) s.add(p, solidBody(p), d);
    }
  }
  const RegimeFrame f = s.measure();
  EXPECT_NEAR(f.thirdAngle_deg[0], a, 1e-9);
  EXPECT_NEAR(f.thirdAngle_deg[2], b, 1e-9);
  EXPECT_GT(f.thirdAngle_deg[1], a);
  EXPECT_LT(f.thirdAngle_deg[1], b);
  EXPECT_NEAR(f.bend_deg, b - a, 1e-9);
  EXPECT_LT(f.thirdAngleSE_deg[0], 1e-9);  // no residuals on a straight segment
}

// --- the run's decision --------------------------------------------------------------------

RegimeFrame frame(double airborne, double flowing, double carried, double lower, double middle,
                  double upper) {
  RegimeFrame f;
  f.airborne = airborne;
  f.flowing = flowing;
  f.carried = carried;
  f.thirdAngle_deg = {lower, middle, upper};
  f.thirdAngleSE_deg = {0.5, 0.5, 0.5};
  f.bend_deg = std::max({lower, middle, upper}) - std::min({lower, middle, upper});
  return f;
}

// With a burst, free flight decides cataracting in place of the gap rule, at the bound given.
TEST(RegimeMeasure, FreeFlightDecidesCataractingWhenTheRunHasABurst) {
  RegimeCriteria k;
  k.freeFlightMin = 0.1;
  const std::vector<RegimeFrame> flat(5, frame(0.05, 0.2, 0.0, 33, 35, 34));  // gap rule: 5 % clear
  EXPECT_EQ(classifyRegime(flat, kOmega).regime, "cataracting");              // no burst
  const RegimeResult below = classifyRegime(flat, kOmega, k, 0.08);
  EXPECT_EQ(below.regime, "rolling");
  EXPECT_TRUE(below.fromFreeFlight);
  EXPECT_DOUBLE_EQ(below.freeFlight, 0.08);
  EXPECT_EQ(classifyRegime(flat, kOmega, k, 0.12).regime, "cataracting");
  EXPECT_THROW(classifyRegime(flat, kOmega, RegimeCriteria{}, 0.12), std::invalid_argument);  // no bound
}

TEST(RegimeMeasure, DecisionOrder) {
  // Every criterion met at once: centrifuging wins, then cataracting, slumping, cascading.
  const RegimeFrame all = frame(0.05, 0.0, 0.3, 20, 50, 20);
  const std::vector<RegimeFrame> f1(5, all);
  EXPECT_EQ(classifyRegime(f1, kOmega).regime, "centrifuging");
  const std::vector<RegimeFrame> f2(5, frame(0.05, 0.0, 0.0, 20, 50, 20));
  EXPECT_EQ(classifyRegime(f2, kOmega).regime, "cataracting");
  const std::vector<RegimeFrame> f3(5, frame(0.0, 0.0, 0.0, 20, 50, 20));
  EXPECT_EQ(classifyRegime(f3, kOmega).regime, "slumping");
  const std::vector<RegimeFrame> f4(5, frame(0.0, 0.2, 0.0, 20, 50, 20));
  EXPECT_EQ(classifyRegime(f4, kOmega).regime, "cascading");
  const std::vector<RegimeFrame> f5(5, frame(0.0, 0.2, 0.0, 33, 35, 34));
  EXPECT_EQ(classifyRegime(f5, kOmega).regime, "rolling");
  EXPECT_EQ(classifyRegime(f1, 0.0).regime, "static");
  EXPECT_EQ(classifyRegime({}, kOmega).regime, "unknown");

  // Thresholds are strict: exactly at them is the next regime down.
  const std::vector<RegimeFrame> atCarried(4, frame(0.0, 0.2, 0.125, 33, 35, 34));
  EXPECT_EQ(classifyRegime(atCarried, kOmega).regime, "rolling");
  // restFraction: 1 of 5 frames at rest = 0.2, not above 0.2; 2 of 5 is slumping.
  std::vector<RegimeFrame> mixed(5, frame(0.0, 0.2, 0.0, 33, 35, 34));
  mixed[0].flowing = 0.005;
  EXPECT_EQ(classifyRegime(mixed, kOmega).regime, "rolling");
  EXPECT_DOUBLE_EQ(classifyRegime(mixed, kOmega).restFraction, 0.2);
  mixed[1].flowing = 0.0;
  EXPECT_EQ(classifyRegime(mixed, kOmega).regime, "slumping");

  // The run's bend: spread of the mean angles, noise from the fits and from the frame scatter.
  std::vector<RegimeFrame> wobbly = {frame(0, 0.2, 0, 30, 36, 42), frame(0, 0.2, 0, 34, 36, 38),
                                     frame(0, 0.2, 0, 26, 36, 46)};
  const RegimeResult w = classifyRegime(wobbly, kOmega);
  EXPECT_DOUBLE_EQ(w.bend_deg, 12.0);  // 42 - 30
  // Scatter: lower {30, 34, 26} sd 4, upper {42, 38, 46} sd 4 -> SE 4/sqrt(3) each (above the
  // fits' sqrt(3 * 0.25) / 3); noise = sqrt(2) * 4 / sqrt(3) = 3.27: 12 - 1.96 x 3.27 = 5.6 > 5,
  // cascading.
  EXPECT_NEAR(w.bendNoise_deg, std::sqrt(2.0) * 4 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(w.regime, "cascading");
  RegimeCriteria strict;
  strict.bendNoiseFactor = 4;  // 12 - 13.1 < 5 < 12 + 13.1: the shape is not resolved
  EXPECT_EQ(classifyRegime(wobbly, kOmega, strict).regime, "rolling or cascading");
  // Flat is rolling only when resolved below 5 deg. Lower third {33, 31, 35}: mean 33, SE 2/sqrt(3);
  // middle 35 throughout (SE from the fits, sqrt(3 * 0.25) / 3): bend 2, noise
  // sqrt(4/3 + 1/12) = 1.19, 2 + 1.96 x 1.19 = 4.33 < 5: rolling.
  std::vector<RegimeFrame> rough = {frame(0, 0.2, 0, 33, 35, 34), frame(0, 0.2, 0, 31, 35, 34),
                                    frame(0, 0.2, 0, 35, 35, 34)};
  const RegimeResult ro = classifyRegime(rough, kOmega);
  EXPECT_DOUBLE_EQ(ro.bend_deg, 2.0);
  EXPECT_NEAR(ro.bendNoise_deg, std::sqrt(4.0 / 3 + 1.0 / 12), 1e-12);
  EXPECT_EQ(ro.regime, "rolling");
  // Lower third {33, 29, 37}: SE 4/sqrt(3), noise sqrt(16/3 + 1/12) = 2.33, 2 + 4.56 > 5 > 2 - 4.56.
  rough[1].thirdAngle_deg[0] = 29;
  rough[2].thirdAngle_deg[0] = 37;
  EXPECT_EQ(classifyRegime(rough, kOmega).regime, "rolling or cascading");
}

TEST(RegimeMeasure, RejectsBadInputNamingTheArgument) {
  const Scene s = latticeBed(kR, 1e-3, flat(30), 1);
  auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  std::vector<Eigen::Vector3d> shortVel(s.vel.begin(), s.vel.end() - 1);
  std::vector<double> shortD(s.d.begin(), s.d.end() - 1);
  EXPECT_NE(message([&] { measureRegimeFrame(s.pos, shortVel, s.d, kR, kOmega); })
                .find("velocity"),
            std::string::npos);
  EXPECT_NE(message([&] { measureRegimeFrame(s.pos, s.vel, shortD, kR, kOmega); })
                .find("diameter_m"),
            std::string::npos);
  EXPECT_NE(message([&] { measureRegimeFrame(s.pos, s.vel, s.d, 0.0, kOmega); })
                .find("drumRadius_m"),
            std::string::npos);
  EXPECT_NE(message([&] { measureRegimeFrame(s.pos, s.vel, s.d, -1.0, kOmega); })
                .find("drumRadius_m"),
            std::string::npos);
  EXPECT_NE(message([&] { measureRegimeFrame(s.pos, s.vel, s.d, kR, NAN); }).find("omega_radps"),
            std::string::npos);
  EXPECT_NE(message([&] { classifyRegime({}, INFINITY); }).find("omega_radps"), std::string::npos);
  RegimeCriteria bad;
  bad.airborneMin = 2;
  EXPECT_NE(message([&] { classifyRegime({}, kOmega, bad); }).find("airborneMin"),
            std::string::npos);
  // An empty frame is not an error: NaN measures, and a run of such frames is unknown.
  const RegimeFrame empty = measureRegimeFrame({}, {}, {}, kR, kOmega);
  EXPECT_TRUE(std::isnan(empty.airborne));
  const std::vector<RegimeFrame> none(3, empty);
  EXPECT_EQ(classifyRegime(none, kOmega).regime, "unknown");
}

}  // namespace
}  // namespace drumseg::analysis
