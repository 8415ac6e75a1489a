#include "study/imaging/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

namespace drumseg::imaging {

namespace {

double rate(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0.0; }

double countRate(int detected, int truth) {
  return truth > 0 ? 1.0 - std::abs(detected - truth) / static_cast<double>(truth) : 0.0;
}

bool windowInside(int x0, int y0, int size, const DrumCircle& drum, double r) {
  for (auto [cx, cy] : {std::pair{x0, y0}, {x0 + size, y0}, {x0, y0 + size},
                        {x0 + size, y0 + size}}) {
    if (!(std::hypot(cx - drum.centreX_px, cy - drum.centreY_px) < r)) return false;
  }
  return true;
}

}  // namespace

void addCounts(RecognitionCounts& t, const RecognitionCounts& c) {
  t.trueBig += c.trueBig;
  t.trueSmall += c.trueSmall;
  t.detectedBig += c.detectedBig;
  t.detectedSmall += c.detectedSmall;
  t.recognisedBig += c.recognisedBig;
  t.recognisedSmall += c.recognisedSmall;
  t.bigSeenAsSmall += c.bigSeenAsSmall;
  t.smallSeenAsBig += c.smallSeenAsBig;
  t.unmatchedDetections += c.unmatchedDetections;
}

double smallConcentration(int nSmall, int nBig, const ImageMixingOptions& m) {
  const double vs = nSmall * std::pow(m.smallDiameter_m, 3.0);
  const double vb = nBig * std::pow(m.bigDiameter_m, 3.0);
  return vs + vb > 0 ? vs / (vs + vb) : 0.0;
}

CellConcentrationError cellConcentrationError(std::span<const TrueBead> beads,
                                              std::span<const Detection> detections,
                                              const DrumCircle& drum,
                                              const ImageMixingOptions& mixing) {
  const analysis::MixingGrid& g = mixing.grid;
  const double R = mixing.drumRadius_m, s = drum.radius_px / R;
  const int n = static_cast<int>(std::ceil((2 * R + g.offsetX_m) / g.cellSize_m)) + 1;
  const int m = static_cast<int>(std::ceil((2 * R + g.offsetY_m) / g.cellSize_m)) + 1;
  // Per cell: visible small, visible big, detected small, detected big.
  std::vector<std::array<int, 4>> counts(static_cast<std::size_t>(n) * m, {0, 0, 0, 0});
  auto cellOf = [&](double x_px, double y_px) -> long {
    const double x = (x_px - drum.centreX_px) / s, y = -(y_px - drum.centreY_px) / s;
    const int i = static_cast<int>(std::floor((x + R + g.offsetX_m) / g.cellSize_m));
    const int j = static_cast<int>(std::floor((y + R + g.offsetY_m) / g.cellSize_m));
    if (i < 0 || j < 0 || i >= n || j >= m) return -1;
    return static_cast<long>(j) * n + i;
  };
  for (const TrueBead& b : beads) {
    const long c = cellOf(b.x_px, b.y_px);
    if (c >= 0) counts[static_cast<std::size_t>(c)][b.small ? 0 : 1]++;
  }
  for (const Detection& d : detections) {
    const long c = cellOf(d.x_px, d.y_px);
    if (c >= 0) counts[static_cast<std::size_t>(c)][d.beadClass == BeadClass::Small ? 2 : 3]++;
  }
  const double bigEquivalents = std::pow(mixing.bigDiameter_m / mixing.smallDiameter_m, 3.0);
  CellConcentrationError e;
  double relSum = 0, sq = 0, weight = 0;
  int relCells = 0;
  for (const auto& c : counts) {
    const double k = c[0] + c[1] * bigEquivalents;
    if (k < g.minOccupancy || k <= 0) continue;
    const double cVis = smallConcentration(c[0], c[1], mixing);
    const double cImg = smallConcentration(c[2], c[3], mixing);
    ++e.cells;
    sq += k * (cImg - cVis) * (cImg - cVis);
    weight += k;
    if (cVis > 0) {
      relSum += std::abs(cImg - cVis) / cVis;
      ++relCells;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  e.rms = weight > 0 ? std::sqrt(sq / weight) : nan;
  e.meanRelative = relCells > 0 ? relSum / relCells : nan;
  return e;
}

std::vector<int> matchDetections(std::vector<TrueBead>& beads,
                                 std::span<const Detection> detections, double factor,
                                 int width_px, int height_px) {
  double maxReach = 1.0;
  for (const TrueBead& b : beads) maxReach = std::max(maxReach, b.radius_px);
  maxReach *= factor;
  const int cellsX = static_cast<int>(std::ceil(width_px / maxReach)) + 1;
  const int cellsY = static_cast<int>(std::ceil(height_px / maxReach)) + 1;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(cellsX) * cellsY);
  auto cellOf = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>(x / maxReach), 0, cellsX - 1);
    const int cy = std::clamp(static_cast<int>(y / maxReach), 0, cellsY - 1);
    return std::pair{cx, cy};
  };
  for (std::size_t b = 0; b < beads.size(); ++b) {
    auto [cx, cy] = cellOf(beads[b].x_px, beads[b].y_px);
    cells[static_cast<std::size_t>(cy) * cellsX + cx].push_back(static_cast<int>(b));
  }
  std::vector<std::tuple<double, int, int>> pairs;  // (distance, detection, bead)
  for (std::size_t d = 0; d < detections.size(); ++d) {
    auto [cx, cy] = cellOf(detections[d].x_px, detections[d].y_px);
    for (int gy = std::max(0, cy - 1); gy <= std::min(cellsY - 1, cy + 1); ++gy) {
      for (int gx = std::max(0, cx - 1); gx <= std::min(cellsX - 1, cx + 1); ++gx) {
        for (int b : cells[static_cast<std::size_t>(gy) * cellsX + gx]) {
          const double dist = std::hypot(detections[d].x_px - beads[b].x_px,
                                         detections[d].y_px - beads[b].y_px);
          if (dist <= factor * beads[b].radius_px) pairs.emplace_back(dist, static_cast<int>(d), b);
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> detectionMatch(detections.size(), -1);
  for (const auto& [dist, d, b] : pairs) {
    if (detectionMatch[d] >= 0 || beads[b].match >= 0) continue;
    detectionMatch[d] = b;
    beads[b].match = d;
  }
  return detectionMatch;
}

RecognitionCounts countInWindow(std::span<const TrueBead> beads,
                                std::span<const Detection> detections,
                                std::span<const int> detectionMatch, double x0, double y0,
                                double x1, double y1) {
  RecognitionCounts c;
  auto in = [&](double x, double y) { return x >= x0 && x < x1 && y >= y0 && y < y1; };
  for (const TrueBead& b : beads) {
    if (!in(b.x_px, b.y_px)) continue;
    (b.small ? c.trueSmall : c.trueBig)++;
    if (b.match < 0) continue;
    const bool seenSmall = detections[b.match].beadClass == BeadClass::Small;
    if (b.small) {
      (seenSmall ? c.recognisedSmall : c.smallSeenAsBig)++;
    } else {
      (seenSmall ? c.bigSeenAsSmall : c.recognisedBig)++;
    }
  }
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (!in(detections[d].x_px, detections[d].y_px)) continue;
    (detections[d].beadClass == BeadClass::Small ? c.detectedSmall : c.detectedBig)++;
    if (detectionMatch[d] < 0) c.unmatchedDetections++;
  }
  return c;
}

void drawSubImages(std::span<const TrueBead> beads, std::span<const Detection> detections,
                   std::span<const int> detectionMatch, const DrumCircle& drum, double margin_px,
                   int width_px, int height_px, const SubImageRule& rule,
                   const ImageMixingOptions& mixing, PhotoValidation& v) {
  const int size = rule.size_px;
  v.subImageSize_px = size;
  if (rule.count <= 0 || size < 8) return;
  std::mt19937_64 rng(rule.seed);
  const double r = drum.radius_px - margin_px;
  std::uniform_real_distribution<double> ux(drum.centreX_px - r, drum.centreX_px + r - size);
  std::uniform_real_distribution<double> uy(drum.centreY_px - r, drum.centreY_px + r - size);
  auto enough = [&] {
    const RecognitionCounts& t = v.subImageTotals;
    return v.subImagesUsed >= rule.maxCount ||
           (v.subImagesUsed >= rule.count && t.trueBig >= rule.minBig &&
            t.trueSmall >= rule.minSmall);
  };
  double errorSum = 0;
  for (int attempt = 0; attempt < 20000 && !enough(); ++attempt) {
    const int x0 = static_cast<int>(std::floor(ux(rng)));
    const int y0 = static_cast<int>(std::floor(uy(rng)));
    if (x0 < 0 || y0 < 0 || x0 + size > width_px || y0 + size > height_px ||
        !windowInside(x0, y0, size, drum, r)) {
      continue;
    }
    bool overlaps = false;
    for (const auto& c : v.subImageCorners) {
      overlaps = overlaps || (std::abs(c[0] - x0) < size && std::abs(c[1] - y0) < size);
    }
    if (rule.nonOverlapping && overlaps) continue;
    const RecognitionCounts c = countInWindow(beads, detections, detectionMatch, x0, y0,
                                              x0 + size, y0 + size);
    if (c.trueBig + c.trueSmall < rule.minBeads) continue;
    v.subImageCorners.push_back({x0, y0});
    ++v.subImagesUsed;
    addCounts(v.subImageTotals, c);
    const double cTrue = smallConcentration(c.trueSmall, c.trueBig, mixing);
    const double cImage = smallConcentration(c.detectedSmall, c.detectedBig, mixing);
    errorSum += cTrue > 0 ? std::abs(cImage - cTrue) / cTrue : 0.0;
  }
  if (v.subImagesUsed > 0) v.subImageMeanConcentrationError = errorSum / v.subImagesUsed;
}

CalibrationWindow calibrateOnBedWindow(const GrayImage& gray, const DrumCircle& drum, int size,
                                       const SpotOptions& base, WindowRank rank) {
  const double r = drum.radius_px - base.maskMargin_px;
  std::vector<std::tuple<double, int, int>> windows;  // (-covered fraction, x0, y0)
  for (int y0 = 0; y0 + size <= gray.height; y0 += size / 2) {
    for (int x0 = 0; x0 + size <= gray.width; x0 += size / 2) {
      if (!windowInside(x0, y0, size, drum, r)) continue;
      double covered = 0, sum = 0, sum2 = 0;
      for (int y = y0; y < y0 + size; ++y) {
        for (int x = x0; x < x0 + size; ++x) {
          const double g = gray.at(x, y);
          covered += g >= 100;
          sum += g;
          sum2 += g * g;
        }
      }
      const double n = static_cast<double>(size) * size;
      const double score = rank == WindowRank::Covered
                               ? covered / n
                               : std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
      windows.emplace_back(-score, x0, y0);
    }
  }
  std::sort(windows.begin(), windows.end());
  std::string lastError = "no " + std::to_string(size) + " px window fits inside the drum";
  for (std::size_t k = 0; k < windows.size() && k < 20; ++k) {
    try {
      const auto [neg, x0, y0] = windows[k];
      return {calibrateSpots(gray, drum, x0, y0, size, base), x0, y0};
    } catch (const std::runtime_error& e) {
      lastError = e.what();
    }
  }
  throw std::runtime_error("calibration failed: " + lastError);
}

double RecognitionCounts::bigRecognition() const { return rate(recognisedBig, trueBig); }
double RecognitionCounts::smallRecognition() const { return rate(recognisedSmall, trueSmall); }
double RecognitionCounts::bigCountRate() const { return countRate(detectedBig, trueBig); }
double RecognitionCounts::smallCountRate() const { return countRate(detectedSmall, trueSmall); }

PhotoValidation validatePhotoMethod(std::span<const Eigen::Vector3d> position_m,
                                    std::span<const double> diameter_m,
                                    std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                    double drumLength_m, const PhotoValidationOptions& options) {
  if (position_m.size() != diameter_m.size() || position_m.size() != isSmall.size()) {
    throw std::invalid_argument("validatePhotoMethod: position_m, diameter_m and isSmall have "
                                "sizes " + std::to_string(position_m.size()) + ", " +
                                std::to_string(diameter_m.size()) + ", " +
                                std::to_string(isSmall.size()) + " (must be equal)");
  }
  if (!(drumLength_m > 0) || !(options.matchRadiusFactor > 0) || !(options.renderDepth_m >= 0)) {
    throw std::invalid_argument("validatePhotoMethod: drumLength_m, matchRadiusFactor must be "
                                "> 0 and renderDepth_m >= 0");
  }
  const double plateZ_m = 0.5 * drumLength_m;
  const std::vector<std::uint8_t> front =
      analysis::frontLayerMask(position_m, diameter_m, drumLength_m, options.visible);

  // The render: beads near the front plate only.
  std::vector<Eigen::Vector3d> pos;
  std::vector<double> radius;
  std::vector<std::uint8_t> small;
  for (std::size_t i = 0; i < position_m.size(); ++i) {
    const double gap = plateZ_m - (position_m[i].z() + 0.5 * diameter_m[i]);
    if (gap > options.renderDepth_m) continue;
    pos.push_back(position_m[i]);
    radius.push_back(0.5 * diameter_m[i]);
    small.push_back(isSmall[i]);
  }
  PhotoValidation v;
  v.photo = render::renderPhoto(pos, radius, small, drumRadius_m, plateZ_m, options.photo);
  const render::PhotoFrame frame = render::photoFrame(options.photo, drumRadius_m);
  v.drum = {frame.centreX_px, frame.centreY_px, frame.drumRadius_px};
  const GrayImage gray = toGray(v.photo);

  // Thresholds: as given, or calibrated on the most bead-covered 150 px window that calibrates.
  v.spotsUsed = options.spots;
  if (options.calibrate) {
    try {
      const CalibrationWindow c =
          calibrateOnBedWindow(gray, v.drum, options.calibrationSize_px, options.spots);
      v.spotsUsed = c.calibration.options;
      v.calibrationX_px = c.x0;
      v.calibrationY_px = c.y0;
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("validatePhotoMethod: ") + e.what());
    }
  }
  v.detections = detectBrightSpots(gray, v.drum, v.spotsUsed);

  // True front beads in pixels, and the matching.
  std::vector<TrueBead> beads;
  for (std::size_t i = 0; i < position_m.size(); ++i) {
    if (!front[i]) continue;
    beads.push_back({frame.toPxX(position_m[i].x()), frame.toPxY(position_m[i].y()),
                     0.5 * diameter_m[i] * frame.pxPerMetre, isSmall[i] != 0});
  }
  const std::vector<int> detectionMatch = matchDetections(
      beads, v.detections, options.matchRadiusFactor, gray.width, gray.height);
  auto countIn = [&](double x0, double y0, double x1, double y1) {
    return countInWindow(beads, v.detections, detectionMatch, x0, y0, x1, y1);
  };
  v.whole = countIn(0, 0, gray.width, gray.height);
  if (v.whole.trueBig == 0 || v.whole.trueSmall == 0) {
    throw std::invalid_argument("validatePhotoMethod: the visible layer holds " +
                                std::to_string(v.whole.trueBig) + " big and " +
                                std::to_string(v.whole.trueSmall) +
                                " small beads; both species are needed");
  }
  for (const TrueBead& b : beads) {
    const bool ok = b.match >= 0 &&
                    (v.detections[b.match].beadClass == BeadClass::Small) == b.small;
    if (!ok) v.notRecognised_px.push_back({b.x_px, b.y_px});
  }
  ImageMixingOptions mixing = options.mixing;
  mixing.drumRadius_m = drumRadius_m;
  v.smallConcentrationTrue = smallConcentration(v.whole.trueSmall, v.whole.trueBig, mixing);
  v.smallConcentrationImage =
      smallConcentration(v.whole.detectedSmall, v.whole.detectedBig, mixing);
  v.smallConcentrationError =
      std::abs(v.smallConcentrationImage - v.smallConcentrationTrue) / v.smallConcentrationTrue;

  v.imageIndex = imageMixingIndex(v.detections, v.drum, mixing);
  const double dSmallRef = analysis::meanSmallDiameter(diameter_m, isSmall);
  v.surfaceIndex = analysis::bulkAndSurfaceMixing(position_m, diameter_m, isSmall, drumRadius_m,
                                                  drumLength_m, dSmallRef, mixing.grid,
                                                  options.surface)
                       .surface;
  {
    analysis::SurfaceLayerRule visibleRule = options.visible;
    v.visibleIndex = analysis::bulkAndSurfaceMixing(position_m, diameter_m, isSmall,
                                                    drumRadius_m, drumLength_m, dSmallRef,
                                                    mixing.grid, visibleRule)
                         .surface;
    v.visibleIndexError = std::abs(v.imageIndex.weightedLacey - v.visibleIndex.weightedLacey);
  }
  const std::vector<std::uint8_t> surfaceLayer =
      analysis::frontLayerMask(position_m, diameter_m, drumLength_m, options.surface);
  for (std::uint8_t in : surfaceLayer) v.surfaceLayerBeads += in;
  v.indexError = std::abs(v.imageIndex.weightedLacey - v.surfaceIndex.weightedLacey);
  v.indexRelativeError = relativeIndexError(v.indexError, v.surfaceIndex.weightedLacey);

  // Random sub-images inside the drum holding at least subImageMinBeads front beads.
  SubImageRule rule;
  rule.count = rule.maxCount = options.subImages;
  rule.size_px = options.subImageSize_px;
  rule.minBeads = options.subImageMinBeads;
  rule.seed = options.subImageSeed;
  drawSubImages(beads, v.detections, detectionMatch, v.drum, v.spotsUsed.maskMargin_px,
                gray.width, gray.height, rule, mixing, v);
  return v;
}

render::Image validationFigure(const PhotoValidation& validation) {
  render::Image out = annotate(validation.photo, validation.detections, validation.drum);
  auto plot = [&](int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    if (x < 0 || y < 0 || x >= out.width || y >= out.height) return;
    std::uint8_t* p = out.at(x, y);
    p[0] = r;
    p[1] = g;
    p[2] = b;
  };
  for (const auto& m : validation.notRecognised_px) {
    const int x = static_cast<int>(std::floor(m[0])), y = static_cast<int>(std::floor(m[1]));
    for (int k = -4; k <= 4; ++k) {
      plot(x + k, y + k, 255, 255, 0);
      plot(x + k, y - k, 255, 255, 0);
    }
  }
  const int size = validation.subImageSize_px;
  for (const auto& c : validation.subImageCorners) {
    for (int k = 0; k <= size; ++k) {
      plot(c[0] + k, c[1], 255, 255, 255);
      plot(c[0] + k, c[1] + size, 255, 255, 255);
      plot(c[0], c[1] + k, 255, 255, 255);
      plot(c[0] + size, c[1] + k, 255, 255, 255);
    }
  }
  return out;
}

double relativeIndexError(double error, double truth) {
  if (std::isnan(error) || std::isnan(truth)) return std::numeric_limits<double>::quiet_NaN();
  return truth > 0 ? error / truth : 0.0;
}

render::Image cropEnlarged(const render::Image& in, int x0, int y0, int w, int h, int scale) {
  render::Image out(w * scale, h * scale, 3);
  for (int y = 0; y < h * scale; ++y) {
    for (int x = 0; x < w * scale; ++x) {
      const std::uint8_t* p = in.at(std::clamp(x0 + x / scale, 0, in.width - 1),
                                    std::clamp(y0 + y / scale, 0, in.height - 1));
      std::copy(p, p + 3, out.at(x, y));
    }
  }
  return out;
}

}  // namespace drumseg::imaging
