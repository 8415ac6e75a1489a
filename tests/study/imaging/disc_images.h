// Synthetic pictures of discs at known centres and radii, for the bead-body tests: each disc a
// ball-like body (brightness from 1 at its centre to 0.7 at its rim, sRGB scaled) over a dark
// background, pixel values the mean over 4x4 samples per pixel (pixel centres at +0.5).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "render/image_io.h"

namespace drumseg::imaging::testing {

struct Disc {
  double x_px = 0, y_px = 0, r_px = 0;
  std::array<double, 3> rgb{160, 160, 160};
  bool big = true;
  double rimShade = 0.7;  // brightness at the rim, x the centre's (1: a flat disc, as glass)
};

inline render::Image discImage(int width, int height, const std::vector<Disc>& discs,
                               std::array<double, 3> background = {20, 20, 20}) {
  render::Image image(width, height, 3);
  std::vector<std::array<double, 3>> sum(static_cast<std::size_t>(width) * height, {0, 0, 0});
  // Coverage by sample: the last disc drawn over a sample wins (discs here do not overlap).
  std::vector<int> owner(static_cast<std::size_t>(width) * height * 16, -1);
  for (std::size_t k = 0; k < discs.size(); ++k) {
    const Disc& d = discs[k];
    for (int y = std::max(0, static_cast<int>(d.y_px - d.r_px - 1)); y <= std::min(height - 1, static_cast<int>(d.y_px + d.r_px + 1)); ++y) {
      for (int x = std::max(0, static_cast<int>(d.x_px - d.r_px - 1)); x <= std::min(width - 1, static_cast<int>(d.x_px + d.r_px + 1)); ++x) {
        for (int s = 0; s < 16; ++s) {
          const double sx = x + (s % 4 + 0.5) / 4, sy = y + (s / 4 + 0.5) / 4;
          if (std::hypot(sx - d.x_px, sy - d.y_px) <= d.r_px) {
            owner[(static_cast<std::size_t>(y) * width + x) * 16 + s] = static_cast<int>(k);
          }
        }
      }
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::array<double, 3> c{0, 0, 0};
      for (int s = 0; s < 16; ++s) {
        const int k = owner[(static_cast<std::size_t>(y) * width + x) * 16 + s];
        if (k < 0) {
          for (int i = 0; i < 3; ++i) c[i] += background[i] / 16;
          continue;
        }
        const Disc& d = discs[static_cast<std::size_t>(k)];
        const double sx = x + (s % 4 + 0.5) / 4, sy = y + (s / 4 + 0.5) / 4;
        const double q = std::min(1.0, std::hypot(sx - d.x_px, sy - d.y_px) / d.r_px);
        const double shade = d.rimShade + (1 - d.rimShade) * std::sqrt(1 - q * q);
        for (int i = 0; i < 3; ++i) c[i] += d.rgb[i] * shade / 16;
      }
      std::uint8_t* p = image.at(x, y);
      for (int i = 0; i < 3; ++i) p[i] = static_cast<std::uint8_t>(std::lround(std::min(255.0, c[i])));
    }
  }
  return image;
}

// Discs on a jittered grid inside a circle (centre cx, cy, radius R px): cells of `spacing` px,
// each holding one disc, big with probability bigShare, its centre moved by up to +-jitter px.
inline std::vector<Disc> gridDiscs(double cx, double cy, double R, double spacing, double rBig,
                                   double rSmall, double bigShare, double jitter,
                                   std::array<double, 3> bigRgb, std::array<double, 3> smallRgb,
                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), p(0, 1);
  std::vector<Disc> discs;
  for (double y = cy - R; y <= cy + R; y += spacing) {
    for (double x = cx - R; x <= cx + R; x += spacing) {
      Disc d;
      d.big = p(rng) < bigShare;
      d.r_px = d.big ? rBig : rSmall;
      d.rgb = d.big ? bigRgb : smallRgb;
      d.x_px = x + jitter * u(rng);
      d.y_px = y + jitter * u(rng);
      if (std::hypot(d.x_px - cx, d.y_px - cy) > R - d.r_px - 3) continue;
      discs.push_back(d);
    }
  }
  return discs;
}

}  // namespace drumseg::imaging::testing
