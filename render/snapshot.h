// Particle snapshots as the camera sees the front plate (paper Figs. 5, 6, 7, 14): an
// orthographic view along -z, the drum rim drawn, big beads golden and small beads mauve on a
// dark background, a title with speed, volume ratio and revolution.
//
// Beads are sphere impostors (vtkPointGaussianMapper with a sphere splat shader): one quad per
// bead, shaded in the fragment shader; nearer beads (larger z) hide those behind them. A bulk
// view is the same call with a caller-chosen subset (for example the mid-plane slice); say so in
// SnapshotLabels::view.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>

#include "render/colour.h"
#include "render/context.h"

namespace drumseg::render {

// One entry per bead; all spans of one size (z_m may be empty).
struct Beads {
  std::span<const double> x_m;                // centre x, drum frame (axis along z)
  std::span<const double> y_m;                // centre y (gravity along -y)
  std::span<const double> radius_m;           // bead radius
  std::span<const std::uint8_t> species;      // 0 = big (golden), 1 = small (mauve)
  std::span<const double> z_m = {};           // optional depth: larger z is nearer the camera
                                              // (front plate at +L/2); empty: all at z = 0,
                                              // later beads drawn over earlier ones
};

// What the title says. Missing fields (NaN, empty) are left out.
struct SnapshotLabels {
  double rpm = std::numeric_limits<double>::quiet_NaN();         // drum speed, rev/min
  std::string volumeRatio;                                       // small:big volume, e.g. "1/2"
  double revolution = std::numeric_limits<double>::quiet_NaN();  // revolutions since start
  std::string view = "front plate";  // what is shown, e.g. "bulk: mid-plane slice |z| < 1 mm"
  std::string title;                 // replaces the composed title when not empty
};

// "2 rpm, ratio 1, revolution 10.0, front plate" (or labels.title when set).
std::string snapshotTitle(const SnapshotLabels& labels);

struct SnapshotScene {
  Beads beads;
  double drumRadius_m = 0.1;  // inner radius of the cylinder, R
  SnapshotLabels labels;
};

struct SnapshotStyle {
  int width_px = 1920;   // the paper's camera resolution
  int height_px = 1200;
  Rgb big = kGolden;
  Rgb small = kMauve;
  Rgb background = kDarkBackground;
  Rgb interior = kDrumInterior;  // inside the drum where no bead is
  Rgb rim = kRim;
  Rgb text = kLabelText;
  bool shaded = true;           // sphere-like shading; false: flat discs of the bead colour
  bool rotationArrow = true;    // draw the sense of rotation (counter-clockwise about +z)
  double titleFontFraction = 0.035;  // title height / image height
};

// Where the drum landed in the image, for callers that measure pixels (tests, image analysis).
// Image coordinates: x to the right, y DOWN from the top row, pixel centres at integer + 0.5.
struct SnapshotGeometry {
  double pixelsPerMetre = 0.0;
  double centreX_px = 0.0;  // drum centre
  double centreY_px = 0.0;
};

// Geometry of a snapshot of the given drum at the given image size (what writeSnapshot uses).
SnapshotGeometry snapshotGeometry(double drumRadius_m, int width_px, int height_px,
                                  double titleFontFraction = 0.035);

// Renders the scene and writes a PNG atomically. Throws std::invalid_argument when the spans
// differ in length, a radius is not positive and finite, a species is not 0 or 1, or the drum
// radius is not positive; std::runtime_error when the file cannot be written.
SnapshotGeometry writeSnapshot(OffscreenContext& context, const SnapshotScene& scene,
                               const SnapshotStyle& style, const std::filesystem::path& path);

// Several snapshots side by side (Fig. 6 by speed, Fig. 7 a sequence, Fig. 14 by ratio):
// panels laid out row by row in `columns` columns, each panel panelWidth_px x panelHeight_px
// with its own title, a figure title above them all.
struct PanelLayout {
  int columns = 4;
  int panelWidth_px = 800;
  int panelHeight_px = 640;
  std::string title;   // figure title; empty: no title band
  int titleBand_px = 70;
};

void writeSnapshotPanels(OffscreenContext& context, std::span<const SnapshotScene> panels,
                         const PanelLayout& layout, const SnapshotStyle& style,
                         const std::filesystem::path& path);

}  // namespace drumseg::render
