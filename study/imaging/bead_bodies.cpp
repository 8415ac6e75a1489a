#include "study/imaging/bead_bodies.h"
#include "study/analysis/check.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "study/imaging/opencv_image.h"

namespace drumseg::imaging {

namespace {

// The scale-normalised LoG of a disc of radius r at sigma = r / sqrt(2), at its centre, per unit
// contrast: (r^2 / sigma^2) exp(-r^2 / (2 sigma^2)) = 2 / e.
const double kDiscResponse = 2.0 / std::numbers::e;

// The chroma's smoothing, x the small radius: a small bead's colour survives it, sensor noise
// on the channels (chroma noise) mostly not.
const double kChromaSmoothing = 0.4;


// The check every study/analysis function makes, naming this code's options.
void requireIn(double v, double lo, double hi, const char* field) {
  analysis::detail::requireInRange("bead-body option", field, v, lo, hi);
}

// Reflections: saturated areas larger than a bead could show (step 1), dilated by a big radius.
cv::Mat glareMask(const cv::Mat& gray, const cv::Mat& inside, const BodyOptions& o,
                  BodyDiagnostics& diag) {
  cv::Mat saturated = (gray >= o.saturatedGray) & inside;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(saturated, labels, stats, centroids, 8, CV_32S);
  const double limit = o.glareAreaFactor * std::numbers::pi * o.bigRadius_px * o.bigRadius_px;
  cv::Mat glare = cv::Mat::zeros(gray.size(), CV_8U);
  for (int k = 1; k < n; ++k) {
    const int area = stats.at<int>(k, cv::CC_STAT_AREA);
    if (area <= limit) continue;
    glare.setTo(255, labels == k);
    diag.glareAreas++;
    diag.glarePixels += area;
  }
  if (diag.glareAreas > 0) {
    // Two big radii: the LoG's reach, so that the glare's own edge gives no bead either.
    const int r = static_cast<int>(std::ceil(2 * o.bigRadius_px));
    cv::dilate(glare, glare,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }
  return glare;
}

// Step 2: gray over its local mean inside the mask, clipped at the body level.
cv::Mat bodyImage(const cv::Mat& gray, const cv::Mat& inside, const BodyOptions& o) {
  cv::Mat m, g, w;
  inside.convertTo(m, CV_32F, 1.0 / 255);
  const double sigma = o.illuminationSigmaFactor * o.bigRadius_px;
  cv::GaussianBlur(gray.mul(m), g, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::GaussianBlur(m, w, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Mat localMean = g / cv::max(w, 1e-3);
  cv::Mat body = gray / cv::max(localMean, 1.0);
  // Outside the drum: the local mean's level, so that the mask's edge is no blob (an empty
  // drum gives none).
  body.setTo(1.0, inside == 0);
  // The body level: the bodyPercentile of the pixels brighter than their local mean (bodies and
  // glints; glints are the few brightest); 1 where there are none (a uniform picture).
  std::vector<float> values;
  for (int y = 0; y < body.rows; ++y) {
    const float* b = body.ptr<float>(y);
    const std::uint8_t* in = inside.ptr<std::uint8_t>(y);
    for (int x = 0; x < body.cols; ++x) {
      if (in[x] && b[x] > 1.05f) values.push_back(b[x]);  // 5% above: not a flat background's rounding
    }
  }
  float level = 1.0f;
  if (!values.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(o.bodyPercentile * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    level = std::max(1.0f, values[static_cast<std::size_t>(k)]);
  }
  cv::min(body, level, body);
  return body / level;
}

// a - b wrapped into (-pi, pi].
double hueDifference(double a, double b) {
  double d = std::remainder(a - b, 2 * std::numbers::pi);
  return d;
}

// Where a hue lies between the small class's hue (0) and the big class's (1), `arc` the signed
// hue difference from small to big: the share along the arc, 0 or 1 (the nearer) off the arc.
double huePosition(double hue, double hueSmall, double arc) {
  if (std::abs(arc) < 1e-9) return 0.5;
  const double phi = hueDifference(hue, hueSmall) / arc;  // 0 at small, 1 at big
  if (phi >= 0 && phi <= 1) return phi;
  // Off the arc: the nearer end, by angle.
  const double toSmall = std::abs(hueDifference(hue, hueSmall));
  const double toBig = std::abs(hueDifference(hue, hueSmall + arc));
  return toBig < toSmall ? 1.0 : 0.0;
}

// Step 3: per-pixel class shares from the a*b* chroma, 0 at gray pixels. With bigHue, also the
// pixel's position along the hue arc between the two classes' hues (CIE a*b* hue angle; 0 the
// small class's, 1 the big class's), which step 5 asks of each centre: a dim pixel of a bead,
// its edge against a dark gap, keeps its bead's hue but moves towards a* = b* = 0, which the
// straight line between the two colours reads as the less saturated class's.
// The chroma is smoothed over sigma_px first (sensor noise on each channel is chroma noise).
void colourWeights(const cv::Mat& rgb, const ClassColours& c, double sigma_px, cv::Mat& big,
                   cv::Mat& small, cv::Mat* bigHue = nullptr) {
  cv::Mat f, lab;
  rgb.convertTo(f, CV_32FC3, 1.0 / 255);
  cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  big.create(rgb.size(), CV_32F);
  small.create(rgb.size(), CV_32F);
  const double dA = c.bigA - c.smallA, dB = c.bigB - c.smallB;
  const double d2 = std::max(dA * dA + dB * dB, 1e-9);
  const double hueSmall = std::atan2(c.smallB, c.smallA), hueBig = std::atan2(c.bigB, c.bigA);
  const double arc = hueDifference(hueBig, hueSmall);  // signed, small -> big
  if (bigHue) bigHue->create(rgb.size(), CV_32F);
  // Gray (chroma below half the weaker class's chroma) counts less, to nothing at 0.
  const double chromaRef =
      0.5 * std::min(std::hypot(c.bigA, c.bigB), std::hypot(c.smallA, c.smallB));
  for (int y = 0; y < rgb.rows; ++y) {
    const cv::Vec3f* p = lab.ptr<cv::Vec3f>(y);
    float* wb = big.ptr<float>(y);
    float* ws = small.ptr<float>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      const double a = p[x][1], b = p[x][2];
      const double t = std::clamp(((a - c.smallA) * dA + (b - c.smallB) * dB) / d2, 0.0, 1.0);
      if (bigHue)
        bigHue->at<float>(y, x) = static_cast<float>(huePosition(std::atan2(b, a), hueSmall, arc));
      const double chroma = chromaRef > 0 ? std::min(1.0, std::hypot(a, b) / chromaRef) : 1.0;
      wb[x] = static_cast<float>(t * chroma);
      ws[x] = static_cast<float>((1 - t) * chroma);
    }
  }
}

// A Gaussian mean over sigma_px of the pixels inside the mask (normalised convolution: the
// drum's edge does not pull it down).
cv::Mat maskedMean(const cv::Mat& image, const cv::Mat& inside, double sigma_px) {
  cv::Mat m, num, den;
  inside.convertTo(m, CV_32F, 1.0 / 255);
  cv::GaussianBlur(image.mul(m), num, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(m, den, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  return num / cv::max(den, 1e-3);
}

// Step 1b, the bed: with colours where the picture is coloured (the chroma averaged over two
// big radii, each pixel's over a small radius first, above a sixth of the weaker class's); in
// gray where it is busy at the beads' scale (the spread of the picture less its blur over two
// big radii, averaged over three) more than kBedContrast x the calmest tenth of the drum (a
// smooth plate, or its noise); all of the drum where its busiest tenth is not kBedContrast x
// its calmest (a frame full of beads).
constexpr double kBedContrast = 3.0;
cv::Mat bedMask(const cv::Mat& rgb, const cv::Mat& gray, const cv::Mat& inside, const BodyOptions& o,
                const ClassColours& colours) {
  const double r = o.bigRadius_px;
  if (colours.valid) {
    cv::Mat f, lab, ch[3], chroma;
    rgb.convertTo(f, CV_32FC3, 1.0 / 255);
    cv::cvtColor(f, lab, cv::COLOR_RGB2Lab);
    // Each pixel's chroma over a small bead's radius first: the magnitude of noise does not
    // average out, the noise itself does.
    cv::GaussianBlur(lab, lab, cv::Size(), o.smallRadius_px, o.smallRadius_px, cv::BORDER_REPLICATE);
    cv::split(lab, ch);
    cv::magnitude(ch[1], ch[2], chroma);
    const double ref = std::min(std::hypot(colours.bigA, colours.bigB), std::hypot(colours.smallA, colours.smallB));
    return (maskedMean(chroma, inside, 2 * r) > ref / 6) & inside;
  }
  cv::Mat smooth, detail;
  cv::GaussianBlur(gray, smooth, cv::Size(), 2 * r, 2 * r, cv::BORDER_REPLICATE);
  detail = gray - smooth;
  cv::Mat energy = maskedMean(detail.mul(detail), inside, 3 * r);
  cv::sqrt(energy, energy);
  std::vector<float> values;
  for (int y = 0; y < energy.rows; ++y) {
    for (int x = 0; x < energy.cols; ++x) {
      if (inside.at<std::uint8_t>(y, x)) values.push_back(energy.at<float>(y, x));
    }
  }
  if (values.empty()) return inside.clone();
  const std::size_t n = values.size();
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 10), values.end());
  const float calm = values[n / 10];
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(9 * n / 10), values.end());
  if (values[9 * n / 10] <= kBedContrast * calm) return inside.clone();  // all bed (or all plate)
  return (energy > kBedContrast * calm) & inside;
}

// Step 4's filter: -sigma^2 LoG at sigma = r / sqrt(2), in units of a disc's response.
cv::Mat blobResponse(const cv::Mat& image, double radius_px) {
  const double sigma = radius_px / std::numbers::sqrt2;
  cv::Mat smooth, lap;
  cv::GaussianBlur(image, smooth, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Laplacian(smooth, lap, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
  return lap * (-sigma * sigma / kDiscResponse);
}

struct Candidate {
  double x = 0, y = 0, score = 0;
  BeadClass beadClass = BeadClass::Big;
  double radius = 0;    // the LoG's (x sizeFactor or smallSizeFactor)
  double apparent = 0;  // the class's apparent radius
};

// Offset of a parabola's vertex through (-1, a), (0, b), (1, c), within half a pixel.
double vertex(float a, float b, float c) {
  const double den = a - 2.0 * b + c;
  return den < 0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0;
}

void localMaxima(const cv::Mat& response, const cv::Mat& allowed, double radius_px,
                 double apparent_px, double peakFactor, double minScore, BeadClass cls,
                 std::vector<Candidate>& out) {
  const int k = std::max(1, static_cast<int>(std::lround(peakFactor * radius_px)));
  cv::Mat dilated;
  cv::dilate(response, dilated,
             cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * k + 1, 2 * k + 1)));
  for (int y = 1; y + 1 < response.rows; ++y) {
    const float* r = response.ptr<float>(y);
    const float* d = dilated.ptr<float>(y);
    const std::uint8_t* ok = allowed.ptr<std::uint8_t>(y);
    for (int x = 1; x + 1 < response.cols; ++x) {
      if (!ok[x] || r[x] < minScore || r[x] < d[x]) continue;
      const float* up = response.ptr<float>(y - 1);
      const float* down = response.ptr<float>(y + 1);
      Candidate c;
      c.x = x + 0.5 + vertex(r[x - 1], r[x], r[x + 1]);
      c.y = y + 0.5 + vertex(up[x], r[x], down[x]);
      c.score = r[x];
      c.beadClass = cls;
      c.radius = radius_px;
      c.apparent = apparent_px;
      out.push_back(c);
    }
  }
}

float sampleAt(const cv::Mat& m, double x_px, double y_px) {
  const int x = std::clamp(static_cast<int>(x_px), 0, m.cols - 1);
  const int y = std::clamp(static_cast<int>(y_px), 0, m.rows - 1);
  return m.at<float>(y, x);
}

}  // namespace

BodyOptions bodyRadiiForDrum(const DrumCircle& drum, double drumRadius_m, double bigDiameter_m,
                             double smallDiameter_m, BodyOptions options) {
  const double s = drum.radius_px / drumRadius_m;
  options.bigRadius_px = 0.5 * bigDiameter_m * s;
  options.smallRadius_px = 0.5 * smallDiameter_m * s;
  return options;
}

void checkBodyOptions(const BodyOptions& o) {
  requireIn(o.smallRadius_px, 0.5, 1e4, "smallRadius_px (the small beads' apparent radius)");
  requireIn(o.bigRadius_px, 1.2 * o.smallRadius_px, 1e4,
            "bigRadius_px (the big beads' apparent radius, at least 1.2 x the small one)");
  requireIn(o.maskMargin_px, 0, 1e4, "maskMargin_px");
  requireIn(o.saturatedGray, 1, 255, "saturatedGray");
  requireIn(o.glareAreaFactor, 0.5, 1e6, "glareAreaFactor");
  requireIn(o.illuminationSigmaFactor, 1, 100, "illuminationSigmaFactor");
  requireIn(o.bodyPercentile, 0.05, 1, "bodyPercentile");
  requireIn(o.sizeFactor, 0.3, 1.5, "sizeFactor");
  requireIn(o.smallSizeFactor, 0.3, 1.5, "smallSizeFactor");
  requireIn(o.minContrast, 0, 10, "minContrast");
  requireIn(o.peakRadiusFactor, 0.1, 2, "peakRadiusFactor");
  requireIn(o.overlapFactor, 0, 1, "overlapFactor");
}

std::vector<Detection> detectBeadBodies(const render::Image& image, const DrumCircle& drum,
                                        const BodyOptions& o, const ClassColours& colours,
                                        BodyDiagnostics* diagnostics) {
  checkBodyOptions(o);
  BodyDiagnostics diag;
  const cv::Mat rgb = toRgbMat(image);
  cv::Mat gray8, gray;
  cv::cvtColor(rgb, gray8, cv::COLOR_RGB2GRAY);
  gray8.convertTo(gray, CV_32F);
  const cv::Mat inside = drumMask(drum, image.width, image.height, o.maskMargin_px);
  const cv::Mat glare = glareMask(gray, inside, o, diag);
  const cv::Mat allowed = bedMask(rgb, gray, inside, o, colours) & (glare == 0);
  const cv::Mat body = bodyImage(gray, inside, o);

  // (Fresh Mats: assigning a product to a Mat that shares `body`'s buffer would overwrite it.)
  cv::Mat bigImage, smallImage, bigHue;
  if (colours.valid) {
    cv::Mat wBig, wSmall;
    colourWeights(rgb, colours, kChromaSmoothing * o.smallRadius_px, wBig, wSmall, &bigHue);
    cv::multiply(body, wBig, bigImage);
    cv::multiply(body, wSmall, smallImage);
  } else {
    bigImage = body;
    smallImage = body;
  }
  // Without colours the size test below compares the two scales' responses, each matched to its
  // class's disc by the same factor; a smaller small scale under-responds to a whole small disc
  // and lets the big scale win (a lone small disc read as big): one factor for both there.
  const double smallFactor = colours.valid ? o.smallSizeFactor : o.sizeFactor;
  const double bigR = o.sizeFactor * o.bigRadius_px, smallR = smallFactor * o.smallRadius_px;
  const cv::Mat rBig = blobResponse(bigImage, bigR);
  const cv::Mat rSmall = blobResponse(smallImage, smallR);
  // Without colours, the size test of step 5 compares the two scales on the same image.
  const cv::Mat rSmallOnBig = colours.valid ? blobResponse(body, smallR) : rSmall;

  std::vector<Candidate> candidates;
  localMaxima(rBig, allowed, bigR, o.bigRadius_px, o.peakRadiusFactor, o.minContrast,
              BeadClass::Big, candidates);
  localMaxima(rSmall, allowed, smallR, o.smallRadius_px, o.peakRadiusFactor, o.minContrast,
              BeadClass::Small, candidates);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });

  std::vector<Candidate> kept;
  std::vector<bool> ambiguous;
  // Kept beads by grid cell (2 big radii wide): a clash is looked for in the 3x3 cells around.
  const double cell = 2.0 * o.bigRadius_px;
  const int gw = static_cast<int>(image.width / cell) + 1, gh = static_cast<int>(image.height / cell) + 1;
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(gw) * gh);
  for (const Candidate& c : candidates) {
    const double bigHere = sampleAt(rBig, c.x, c.y);
    const double smallHere = sampleAt(rSmallOnBig, c.x, c.y);
    if (!colours.valid && c.beadClass == BeadClass::Big && bigHere <= smallHere) continue;
    // With colours, a centre has its class's hue (nearer its own end of the hue arc): the small
    // scale's maxima on a big bead's dim rim, which the straight-line shares half give to the
    // small class, go.
    if (colours.valid && (sampleAt(bigHue, c.x, c.y) >= 0.5) != (c.beadClass == BeadClass::Big))
      continue;
    const int cx = static_cast<int>(c.x / cell), cy = static_cast<int>(c.y / cell);
    bool clash = false;
    for (int gy = std::max(0, cy - 1); gy <= std::min(gh - 1, cy + 1) && !clash; ++gy) {
      for (int gx = std::max(0, cx - 1); gx <= std::min(gw - 1, cx + 1) && !clash; ++gx) {
        for (std::size_t j : grid[static_cast<std::size_t>(gy) * gw + gx]) {
          const Candidate& k = kept[j];
          // No two visible beads' centres closer than overlapFactor x (r_i + r_j) (the LoG radii), nor one inside
          // the other's disc (0.9 x the larger apparent radius): this also drops the small-scale
          // maxima that ring the inside of a big bead's edge.
          const double rLarger = std::max(c.apparent, k.apparent);
          const double dmin = std::max(o.overlapFactor * (c.radius + k.radius), 0.9 * rLarger);
          if (std::hypot(c.x - k.x, c.y - k.y) < dmin) {
            clash = true;
            break;
          }
        }
      }
    }
    if (clash) continue;
    grid[static_cast<std::size_t>(cy) * gw + cx].push_back(kept.size());
    kept.push_back(c);
    // Ambiguous: the two scales (or, with colours, the two classes' responses) within 20%.
    const double other = c.beadClass == BeadClass::Big ? sampleAt(rSmall, c.x, c.y)
                                                        : sampleAt(rBig, c.x, c.y);
    ambiguous.push_back(other > 0.8 * c.score);
  }

  std::vector<Detection> out;
  out.reserve(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Candidate& c = kept[i];
    Detection d;
    d.x_px = c.x;
    d.y_px = c.y;
    d.beadClass = c.beadClass;
    const double r = c.apparent;
    d.area_px = static_cast<int>(std::lround(std::numbers::pi * r * r));
    d.peakGray = static_cast<int>(std::lround(sampleAt(gray, c.x, c.y)));
    d.ambiguous = ambiguous[i];
    diag.ambiguous += d.ambiguous ? 1 : 0;
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const Detection& a, const Detection& b) {
    return a.y_px != b.y_px ? a.y_px < b.y_px : a.x_px < b.x_px;
  });
  if (diagnostics) *diagnostics = diag;
  return out;
}

ScaleResponse classScaleResponse(const render::Image& image, const DrumCircle& drum,
                                 const BodyOptions& o, const ClassColours& colours,
                                 BeadClass colourClass) {
  checkBodyOptions(o);
  const cv::Mat rgb = toRgbMat(image);
  cv::Mat gray8, gray;
  cv::cvtColor(rgb, gray8, cv::COLOR_RGB2GRAY);
  gray8.convertTo(gray, CV_32F);
  const cv::Mat inside = drumMask(drum, image.width, image.height, o.maskMargin_px);
  const cv::Mat body = bodyImage(gray, inside, o);
  cv::Mat wBig, wSmall, weighted;
  colourWeights(rgb, colours, kChromaSmoothing * o.smallRadius_px, wBig, wSmall);
  cv::multiply(body, colourClass == BeadClass::Big ? wBig : wSmall, weighted);
  ScaleResponse r;
  for (int k = 0; k < 2; ++k) {
    const double apparent = k == 0 ? o.bigRadius_px : o.smallRadius_px;
    const double radius = (k == 0 ? o.sizeFactor : o.smallSizeFactor) * apparent;
    std::vector<Candidate> peaks;
    localMaxima(blobResponse(weighted, radius), inside, radius, apparent, o.peakRadiusFactor,
                o.minContrast, colourClass, peaks);
    double sum = 0;
    for (const Candidate& c : peaks) sum += c.score;
    (k == 0 ? r.big : r.small) = peaks.empty() ? 0 : sum / static_cast<double>(peaks.size());
  }
  return r;
}

}  // namespace drumseg::imaging
