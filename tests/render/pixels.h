// Test helpers: read a PNG back (through render::readPng) as top-down RGB and classify pixels.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vtkImageData.h>

#include "render/context.h"

namespace drumseg::render::test {

struct Pixels {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // top row first
  const std::uint8_t* at(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
};

inline Pixels load(const std::filesystem::path& path) {
  auto image = readPng(path);
  int d[3];
  image->GetDimensions(d);
  const int nc = image->GetNumberOfScalarComponents();
  Pixels p;
  p.width = d[0];
  p.height = d[1];
  p.rgb.resize(3 * static_cast<std::size_t>(d[0]) * d[1]);
  for (int y = 0; y < d[1]; ++y)
    for (int x = 0; x < d[0]; ++x) {
      // VTK row 0 is the bottom row.
      auto* src = static_cast<std::uint8_t*>(image->GetScalarPointer(x, d[1] - 1 - y, 0));
      for (int c = 0; c < 3; ++c) p.rgb[3 * (static_cast<std::size_t>(y) * d[0] + x) + c] =
          src[std::min(c, nc - 1)];
    }
  return p;
}

// Bead colours by hue, robust to the impostor shading (which scales the colour by 0.5-1 and adds
// a little white): golden has green > blue, mauve blue > green, both clearly chromatic; the
// background, drum interior, rim and text are grey (max - min channel < 20).
enum class Kind { Other, Golden, Mauve };
inline Kind classify(const std::uint8_t* p) {
  const int r = p[0], g = p[1], b = p[2];
  const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo < 30 || r < g || r < b) return Kind::Other;
  if (g > b + 15) return Kind::Golden;
  if (b > g + 15) return Kind::Mauve;
  return Kind::Other;
}

inline std::filesystem::path outDir() {
  return std::filesystem::path(DRUMSEG_BINARY_DIR) / "render_test_out";
}

}  // namespace drumseg::render::test
