#include "render/photo.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace drumseg::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("renderPhoto: " + what);
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// A reproducible number in [0, 1) from a bead index and the seed (splitmix64).
double hashUnit(std::uint64_t index, std::uint64_t seed) {
  std::uint64_t z = index * 0x9E3779B97F4A7C15ull + seed + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

// Light reaching the picture at (x, y): a linear top-to-bottom gradient and a radial vignette.
struct Illumination {
  double gradient, vignette, cx, cy, radius, height;
  double at(double x, double y) const {
    const double top = 0.5 - y / height;  // +0.5 at the top edge, -0.5 at the bottom
    const double rr = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
    return std::max(0.0, (1.0 + gradient * top) * (1.0 - vignette * std::min(rr, 1.5)));
  }
};

}  // namespace

PhotoFrame photoFrame(const PhotoOptions& options, double drumRadius_m) {
  require(std::isfinite(drumRadius_m) && drumRadius_m > 0,
          "drum radius " + std::to_string(drumRadius_m) + " m, need > 0");
  require(options.width_px >= 16 && options.width_px <= 16384 && options.height_px >= 16 &&
              options.height_px <= 16384,
          "picture size " + std::to_string(options.width_px) + "x" +
              std::to_string(options.height_px) + " px, need 16-16384 each way");
  PhotoFrame frame;
  frame.drumRadius_px = options.drumRadius_px > 0 ? options.drumRadius_px
                                                  : 0.48 * options.height_px;
  frame.centreX_px = options.centreX_px >= 0 ? options.centreX_px : 0.5 * options.width_px;
  frame.centreY_px = options.centreY_px >= 0 ? options.centreY_px : 0.5 * options.height_px;
  const double r = frame.drumRadius_px;
  require(frame.centreX_px - r >= 0 && frame.centreX_px + r <= options.width_px &&
              frame.centreY_px - r >= 0 && frame.centreY_px + r <= options.height_px,
          "drum circle (centre " + std::to_string(frame.centreX_px) + ", " +
              std::to_string(frame.centreY_px) + " px, radius " + std::to_string(r) +
              " px) is not inside the " + std::to_string(options.width_px) + "x" +
              std::to_string(options.height_px) + " picture");
  frame.pxPerMetre = r / drumRadius_m;
  return frame;
}

Image renderPhoto(std::span<const Eigen::Vector3d> position_m, std::span<const double> radius_m,
                  std::span<const std::uint8_t> isSmall, double drumRadius_m,
                  double frontPlateZ_m, const PhotoOptions& options) {
  require(position_m.size() == radius_m.size() && position_m.size() == isSmall.size(),
          "position_m, radius_m and isSmall have sizes " + std::to_string(position_m.size()) +
              ", " + std::to_string(radius_m.size()) + ", " + std::to_string(isSmall.size()) +
              " (must be equal)");
  require(options.highlightAreaFraction > 0 && options.highlightAreaFraction < 0.8,
          "highlightAreaFraction " + std::to_string(options.highlightAreaFraction) +
              ", need (0, 0.8)");
  require(options.supersampling >= 1 && options.supersampling <= 8,
          "supersampling " + std::to_string(options.supersampling) + ", need 1-8");
  require(options.noiseSigma >= 0 && options.illuminationGradient >= 0 &&
              options.illuminationGradient <= 1.5 && options.vignette >= 0 &&
              options.vignette <= 0.6,
          "noiseSigma " + std::to_string(options.noiseSigma) + " (>= 0), illuminationGradient " +
              std::to_string(options.illuminationGradient) + " (0-1.5), vignette " +
              std::to_string(options.vignette) + " (0-0.6)");
  require(options.highlightGain > 0 && options.psfSigma_px >= 0 && options.psfSigma_px <= 4,
          "highlightGain " + std::to_string(options.highlightGain) + " (> 0), psfSigma_px " +
              std::to_string(options.psfSigma_px) + " (0-4)");
  require(options.depthFalloff_m > 0 && options.lightDirection.norm() > 0 &&
              options.ambient >= 0 && options.ambient <= 1,
          "depthFalloff_m > 0, a non-zero lightDirection and ambient in [0, 1] are required");
  const PhotoFrame frame = photoFrame(options, drumRadius_m);
  const int width = options.width_px, height = options.height_px;
  const Illumination light{options.illuminationGradient, options.vignette, frame.centreX_px,
                           frame.centreY_px, frame.drumRadius_px, static_cast<double>(height)};

  // Linear float buffer (gray levels before the sensor clips), RGB.
  std::vector<float> buffer(static_cast<std::size_t>(width) * height * 3);
  const double rIn = frame.drumRadius_px, rOut = frame.drumRadius_px + options.rimWidth_px;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double dx = x + 0.5 - frame.centreX_px, dy = y + 0.5 - frame.centreY_px;
      const double r = std::sqrt(dx * dx + dy * dy);
      // Anti-aliased ring: weights of inside, rim, outside over one pixel of edge.
      const double inside = 1.0 - smoothstep(rIn - 0.5, rIn + 0.5, r);
      const double outside = smoothstep(rOut - 0.5, rOut + 0.5, r);
      const double rim = std::max(0.0, 1.0 - inside - outside);
      // The wall's edge catches the lamp from above: brighter at the top of the ring.
      const double rimShade = 0.55 + 0.45 * std::max(0.0, -dy / std::max(r, 1.0));
      const double lit = light.at(x + 0.5, y + 0.5);
      float* px = &buffer[(static_cast<std::size_t>(y) * width + x) * 3];
      for (int c = 0; c < 3; ++c) {
        px[c] = static_cast<float>(lit * (inside * options.backPlateRgb[c] +
                                          rim * rimShade * options.rimRgb[c] +
                                          outside * options.backgroundRgb[c]));
      }
    }
  }

  // Shading constants. H is the Blinn half vector between the lamp and the camera (+z); the
  // highlight is the cap of normals within alpha of H, whose projection covers
  // sin^2(alpha) cos(beta) of the disc (beta = angle of H from the view axis).
  const Eigen::Vector3d lightDir = options.lightDirection.normalized();
  const Eigen::Vector3d half = (lightDir + Eigen::Vector3d(0, 0, 1)).normalized();
  const double cosBeta = half.z();
  const double sinAlpha = std::sqrt(std::min(0.95, options.highlightAreaFraction / cosBeta));
  const double alpha = std::asin(sinAlpha);
  const double edge = options.highlightEdge_deg * kPi / 180.0;
  const double capLo = std::cos(alpha + edge), capHi = std::cos(std::max(0.0, alpha - edge));

  std::vector<std::size_t> order(position_m.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return position_m[a].z() < position_m[b].z();  // far (small z) first
  });

  const int ss = options.supersampling;
  const double invSamples = 1.0 / (ss * ss);
  for (std::size_t i : order) {
    const double rPx = radius_m[i] * frame.pxPerMetre;
    if (!(rPx > 0)) continue;
    const double cx = frame.toPxX(position_m[i].x()), cy = frame.toPxY(position_m[i].y());
    const double gap = std::max(0.0, frontPlateZ_m - (position_m[i].z() + radius_m[i]));
    const double bright = std::exp(-gap / options.depthFalloff_m) *
                          (1.0 + options.colourJitter * (2.0 * hashUnit(i, options.seed) - 1.0));
    const Eigen::Vector3d& albedo = isSmall[i] ? options.smallRgb : options.bigRgb;
    const int x0 = std::max(0, static_cast<int>(std::floor(cx - rPx)));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(cx + rPx)));
    const int y0 = std::max(0, static_cast<int>(std::floor(cy - rPx)));
    const int y1 = std::min(height - 1, static_cast<int>(std::floor(cy + rPx)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        double sum[3] = {0, 0, 0};
        int covered = 0;
        const double lit = light.at(x + 0.5, y + 0.5) * bright;
        for (int sy = 0; sy < ss; ++sy) {
          for (int sx = 0; sx < ss; ++sx) {
            const double u = (x + (sx + 0.5) / ss - cx) / rPx;   // right
            const double v = -(y + (sy + 0.5) / ss - cy) / rPx;  // up
            const double d2 = u * u + v * v;
            if (d2 >= 1.0) continue;
            const double w = std::sqrt(1.0 - d2);
            const double nl = u * lightDir.x() + v * lightDir.y() + w * lightDir.z();
            const double nh = u * half.x() + v * half.y() + w * half.z();
            const double diffuse = options.ambient + (1.0 - options.ambient) * std::max(0.0, nl);
            const double nh2 = nh * nh, nh4 = nh2 * nh2, nh8 = nh4 * nh4;
            const double spec = options.highlightGain * smoothstep(capLo, capHi, nh) +
                                options.glossStrength * nh8 * nh8 * nh8 * nh8;  // (n.H)^32
            for (int c = 0; c < 3; ++c) sum[c] += lit * (albedo[c] * diffuse + 255.0 * spec);
            ++covered;
          }
        }
        if (covered == 0) continue;
        const double coverage = covered * invSamples;
        float* px = &buffer[(static_cast<std::size_t>(y) * width + x) * 3];
        for (int c = 0; c < 3; ++c) {
          px[c] = static_cast<float>((1.0 - coverage) * px[c] + sum[c] * invSamples);
        }
      }
    }
  }

  // Lens blur on the linear radiance (separable Gaussian), then the sensor clips: a saturated
  // highlight blooms by a fraction of a pixel, as in a real photo.
  if (options.psfSigma_px > 0) {
    const int reach = static_cast<int>(std::ceil(3.0 * options.psfSigma_px));
    std::vector<float> kernel(2 * reach + 1);
    double norm = 0;
    for (int k = -reach; k <= reach; ++k) {
      norm += kernel[k + reach] = static_cast<float>(
          std::exp(-0.5 * k * k / (options.psfSigma_px * options.psfSigma_px)));
    }
    for (float& k : kernel) k = static_cast<float>(k / norm);
    std::vector<float> tmp(buffer.size());
    auto pass = [&](const std::vector<float>& in, std::vector<float>& out, int stepX, int stepY) {
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          float acc[3] = {0, 0, 0};
          for (int k = -reach; k <= reach; ++k) {
            const int sx = std::clamp(x + k * stepX, 0, width - 1);
            const int sy = std::clamp(y + k * stepY, 0, height - 1);
            const float* p = &in[(static_cast<std::size_t>(sy) * width + sx) * 3];
            const float wk = kernel[k + reach];
            acc[0] += wk * p[0];
            acc[1] += wk * p[1];
            acc[2] += wk * p[2];
          }
          float* q = &out[(static_cast<std::size_t>(y) * width + x) * 3];
          q[0] = acc[0];
          q[1] = acc[1];
          q[2] = acc[2];
        }
      }
    };
    pass(buffer, tmp, 1, 0);
    pass(tmp, buffer, 0, 1);
  }

  Image image(width, height, 3);
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(options.noiseSigma));
  const bool noisy = options.noiseSigma > 0;
  for (std::size_t k = 0; k < buffer.size(); ++k) {
    const float value = buffer[k] + (noisy ? noise(rng) : 0.0f);
    image.pixels[k] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
  }
  return image;
}

}  // namespace drumseg::render
