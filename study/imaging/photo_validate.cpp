#include "study/imaging/photo_validate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include "study/imaging/body_reading.h"
#include "study/imaging/default_reading.h"

namespace drumseg::imaging {

MethodRun runMethodAsUser(const render::Image& picture, int calibrationSize_px,
                          PhotoMethod method, const ImageMixingOptions& mixing,
                          const std::optional<DrumCircle>& givenDrum) {
  MethodRun m;
  m.method = method;
  const GrayImage gray = toGray(picture);
  try {
    m.drum = givenDrum ? *givenDrum : detectDrum(gray, "the picture");
    checkDrumCircle(m.drum, gray.width, gray.height, "the picture");
  } catch (const std::exception& e) {
    m.failure = e.what();
    return m;
  }
  const double bigRadius_px = 0.5 * mixing.bigDiameter_m * m.drum.radius_px / mixing.drumRadius_m;
  if (method == PhotoMethod::BeadBody) {
    BodyReading b = readBeadBodies(picture, m.drum, mixing.drumRadius_m, mixing.bigDiameter_m,
                                   mixing.smallDiameter_m, calibrationSize_px);
    m.check = checkBodyReading(b, hasColour(picture));
    m.origin = std::move(b.origin);
    m.calibrationX_px = b.learnt.colours.valid ? b.learnt.windowX_px : -1;
    m.calibrationY_px = b.learnt.colours.valid ? b.learnt.windowY_px : -1;
    m.detections = std::move(b.detections);
    return m;
  }
  SpotReading r = readWithBedCalibration(gray, m.drum, {}, calibrationSize_px);
  m.check = checkBrightSpotReading(r.detections, r.spots, std::numbers::pi * bigRadius_px * bigRadius_px);
  m.spots = r.spots;
  m.origin = std::move(r.origin);
  m.calibrationX_px = r.windowX_px;
  m.calibrationY_px = r.windowY_px;
  m.detections = std::move(r.detections);
  return m;
}

std::vector<TrueBead> visibleBeads(const PovrayPhoto& photo, const BedFrame& frame,
                                   double minVisibleFraction) {
  std::vector<TrueBead> beads;
  const auto& p = photo.rays.projection;
  for (std::size_t k = 0; k < photo.beads.size(); ++k) {
    if (!photo.visibility.visible(k, minVisibleFraction)) continue;
    const std::size_t b = photo.beads[k];
    const double r_px = 0.5 * frame.diameter_m[b] * p.focal_px / (p.cameraZ_m - frame.position_m[b].z());
    beads.push_back({photo.visibility.apparent_px[k].x(), photo.visibility.apparent_px[k].y(),
                     r_px, frame.isSmall[b] != 0});
  }
  return beads;
}

namespace {

// The index of the visible beads (true centres and diameters) and of the simulation's surface
// layer, on the image's grid.
void truthIndices(const PovrayPhoto& photo, const BedFrame& frame,
                  const PhotoValidateOptions& options, const ImageMixingOptions& mixing,
                  PhotoValidation& t, double& shuffledMean, double& shuffledSd) {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> d;
  std::vector<std::uint8_t> small;
  for (std::size_t k = 0; k < photo.beads.size(); ++k) {
    if (!photo.visibility.visible(k, options.minVisibleFraction)) continue;
    const std::size_t b = photo.beads[k];
    xy.emplace_back(frame.position_m[b].x(), frame.position_m[b].y());
    d.push_back(frame.diameter_m[b]);
    small.push_back(frame.isSmall[b]);
  }
  const double dSmallRef = analysis::meanSmallDiameter(frame.diameter_m, frame.isSmall);
  t.visibleIndex = analysis::mixingIndex(xy, d, small, frame.drumRadius_m, dSmallRef, mixing.grid);
  // The shuffled floor: classes (diameter and species together) permuted among the positions.
  std::mt19937_64 rng(28);
  std::vector<std::size_t> order(xy.size());
  std::vector<double> ds(xy.size());
  std::vector<std::uint8_t> ss(xy.size());
  double sum = 0, sum2 = 0;
  for (int k = 0; k < ScoredPhoto::kShuffles; ++k) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t i = 0; i < order.size(); ++i) {
      ds[i] = d[order[i]];
      ss[i] = small[order[i]];
    }
    const double m =
        analysis::mixingIndex(xy, ds, ss, frame.drumRadius_m, dSmallRef, mixing.grid).weightedLacey;
    sum += m;
    sum2 += m * m;
  }
  const double n = ScoredPhoto::kShuffles;
  shuffledMean = sum / n;
  shuffledSd = std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)));
  const analysis::LayerMixing layers = analysis::bulkAndSurfaceMixing(
      frame.position_m, frame.diameter_m, frame.isSmall, frame.drumRadius_m, frame.drumLength_m,
      dSmallRef, mixing.grid, options.surface);
  t.surfaceIndex = layers.surface;
  t.surfaceLayerBeads = layers.surfaceParticles;
}

}  // namespace

ScoredPhoto scorePhoto(const render::Image& picture, const PovrayPhoto& photo,
                       const BedFrame& frame, const PhotoValidateOptions& options) {
  ScoredPhoto s;
  ImageMixingOptions mixing = options.mixing;
  mixing.drumRadius_m = frame.drumRadius_m;
  s.method = runMethodAsUser(picture, options.calibrationSize_px, options.method, mixing, options.givenDrum);
  if (!s.method.failure.empty()) return s;
  PhotoValidation& t = s.table;
  t.drum = s.method.drum;
  t.spotsUsed = s.method.spots;
  t.calibrationX_px = s.method.calibrationX_px;
  t.calibrationY_px = s.method.calibrationY_px;
  t.detections = s.method.detections;
  std::vector<TrueBead> beads = visibleBeads(photo, frame, options.minVisibleFraction);
  const std::vector<int> match =
      matchDetections(beads, t.detections, options.matchRadiusFactor, picture.width, picture.height);
  t.whole = countInWindow(beads, t.detections, match, 0, 0, picture.width, picture.height);
  for (const TrueBead& b : beads) {
    if (b.match < 0 || (t.detections[b.match].beadClass == BeadClass::Small) != b.small) {
      t.notRecognised_px.push_back({b.x_px, b.y_px});
    }
  }
  t.smallConcentrationTrue = smallConcentration(t.whole.trueSmall, t.whole.trueBig, mixing);
  t.smallConcentrationImage = smallConcentration(t.whole.detectedSmall, t.whole.detectedBig, mixing);
  t.smallConcentrationError = t.smallConcentrationTrue > 0
      ? std::abs(t.smallConcentrationImage - t.smallConcentrationTrue) / t.smallConcentrationTrue
      : 0.0;
  t.imageIndex = imageMixingIndex(t.detections, t.drum, mixing);
  truthIndices(photo, frame, options, mixing, t, s.shuffledIndexMean, s.shuffledIndexSd);
  s.cells = cellConcentrationError(beads, t.detections, t.drum, mixing);
  t.visibleIndexError = std::abs(t.imageIndex.weightedLacey - t.visibleIndex.weightedLacey);
  t.indexError = std::abs(t.imageIndex.weightedLacey - t.surfaceIndex.weightedLacey);
  t.indexRelativeError = relativeIndexError(t.indexError, t.surfaceIndex.weightedLacey);
  s.visibleIndexRelativeError = relativeIndexError(t.visibleIndexError, t.visibleIndex.weightedLacey);
  drawSubImages(beads, t.detections, match, t.drum, t.spotsUsed.maskMargin_px, picture.width,
                picture.height, options.subImages, mixing, t);
  // The camera's own drum circle: the inner rim on the plate's inner face, through the plate.
  const Eigen::Vector2d rim =
      apparentPixel(photo.rays, {frame.drumRadius_m, 0.0, photo.rays.plateInnerZ_m});
  const auto& p = photo.rays.projection;
  s.drumCentreError_px = std::hypot(t.drum.centreX_px - p.centreX_px, t.drum.centreY_px - p.centreY_px);
  s.drumRadiusError_px = t.drum.radius_px - (rim.x() - p.centreX_px);
  return s;
}

std::vector<std::pair<std::string, std::vector<double>>> robustnessSweeps() {
  return {{"noise", {0, 2, 4, 8, 12, 16, 24, 32}},
          {"defocus", {0, 0.5, 1, 1.5, 2, 3}},
          {"gradient", {0, 0.25, 0.5, 0.75, 1.0, 1.5}},
          {"jpeg", {100, 90, 75, 50, 30, 15}},
          {"shutter", {0.005, 0.1, 0.3, 1, 3, 10}}};
}

CameraEffects effectFor(const std::string& effect, double parameter) {
  CameraEffects e;
  if (effect == "noise") {
    e.noiseSigma = parameter;
  } else if (effect == "defocus") {
    e.defocusRadius_px = parameter;
  } else if (effect == "gradient") {
    e.illuminationGradient = parameter;
  } else if (effect == "jpeg") {
    e.jpegQuality = static_cast<int>(parameter);
  } else if (effect == "shutter") {
    e.shutter_s = 1e-3 * parameter;  // the sweep is in ms
  } else {
    throw std::invalid_argument("effectFor: unknown effect '" + effect + "'");
  }
  return e;
}

PooledScore poolScores(std::span<const ScoredPhoto> scores, const ImageMixingOptions& mixing) {
  PooledScore p;
  double subImageErrorSum = 0;
  for (const ScoredPhoto& s : scores) {
    addCounts(p.whole, s.table.whole);
    addCounts(p.subImages, s.table.subImageTotals);
    p.subImagesUsed += s.table.subImagesUsed;
    subImageErrorSum += s.table.subImageMeanConcentrationError * s.table.subImagesUsed;
    p.meanVisibleIndexRelativeError += s.visibleIndexRelativeError / scores.size();
    p.meanVisibleIndexError += s.table.visibleIndexError / scores.size();
    p.maxVisibleIndexRelativeError = std::max(p.maxVisibleIndexRelativeError, s.visibleIndexRelativeError);
    p.meanSurfaceIndexRelativeError += s.table.indexRelativeError / scores.size();
  }
  if (p.subImagesUsed > 0) p.subImageMeanConcentrationError = subImageErrorSum / p.subImagesUsed;
  const double cTrue = smallConcentration(p.whole.trueSmall, p.whole.trueBig, mixing);
  const double cImage = smallConcentration(p.whole.detectedSmall, p.whole.detectedBig, mixing);
  p.smallConcentrationError = cTrue > 0 ? std::abs(cImage - cTrue) / cTrue : 0.0;
  return p;
}

void turnAsSolidBody(BedFrame& frame, double rpm) {
  const double omega = rpm * 2.0 * M_PI / 60.0;
  frame.velocity_mps.resize(frame.position_m.size());
  for (std::size_t i = 0; i < frame.position_m.size(); ++i) {
    const Eigen::Vector3d& p = frame.position_m[i];
    frame.velocity_mps[i] = omega * Eigen::Vector3d(-p.y(), p.x(), 0.0);
  }
}

RobustnessPoint robustnessPoint(const std::string& effect, double parameter,
                                std::span<const PhotoTile> tiles, const PhotoValidateOptions& options) {
  const CameraEffects e = effectFor(effect, parameter);
  RobustnessPoint r;
  r.effect = effect;
  r.parameter = parameter;
  std::vector<ScoredPhoto> scores;
  for (const PhotoTile& t : tiles) {
    const render::Image picture = applyCameraEffects(
        t.photo->picture, e,
        effect == "shutter" ? imageVelocity(*t.photo, *t.frame) : std::vector<Eigen::Vector2f>{});
    scores.push_back(scorePhoto(picture, *t.photo, *t.frame, options));
    if (r.failure.empty() && !scores.back().method.failure.empty()) r.failure = scores.back().method.failure;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!r.failure.empty()) {
    r.bigRecognition = r.smallRecognition = r.visibleIndexRelativeError = r.concentrationError = nan;
    return r;
  }
  const PooledScore p = poolScores(scores, options.mixing);
  r.bigRecognition = p.whole.bigRecognition();
  r.smallRecognition = p.whole.smallRecognition();
  r.visibleIndexRelativeError = p.meanVisibleIndexRelativeError;
  r.concentrationError = p.smallConcentrationError;
  return r;
}

}  // namespace drumseg::imaging
