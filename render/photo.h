// Photo-like front view of a simulated bed: what the paper's camera sees through the acrylic
// front plate (seed, "Experimental method", step 1). A CPU rasteriser, deterministic for a seed:
// dark background, the drum rim, each bead a shaded sphere (big golden, small mauve) lit by an
// oblique lamp above the drum, so that each bead shows one specular highlight whose bright area
// is about 16 px for a big bead (1.8 mm) and 4 px for a small one (0.85 mm) when the 200 mm
// drum fills the height of a 1920x1200 frame (the paper's step 4). Beads are drawn far to near
// (painter's order by z); beads behind the front layer are dimmed with their distance from the
// plate, as the front layer shades them.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "render/image_io.h"

namespace drumseg::render {

struct PhotoOptions {
  int width_px = 1920;
  int height_px = 1200;
  // Drum (inside of the cylinder) in the picture. drumRadius_px <= 0: 0.48 * height_px, which
  // leaves the rim inside the frame; the centre defaults to the picture centre (centreX_px < 0).
  double drumRadius_px = 0.0;
  double centreX_px = -1.0;
  double centreY_px = -1.0;
  double rimWidth_px = 18.0;              // the drum's wall seen edge-on, a gray ring outside R

  Eigen::Vector3d bigRgb{212, 175, 55};   // golden glass (paper, Table 2 photos)
  Eigen::Vector3d smallRgb{176, 96, 160}; // mauve glass
  Eigen::Vector3d backgroundRgb{14, 14, 18};  // outside the drum
  Eigen::Vector3d backPlateRgb{32, 33, 36};   // steel back plate seen between beads
  Eigen::Vector3d rimRgb{96, 98, 104};

  // Lamp direction (towards the lamp; x right, y up, z towards the camera): above and in front.
  Eigen::Vector3d lightDirection{0.0, 0.45, 0.89};
  double ambient = 0.35;           // diffuse = ambient + (1 - ambient) * max(0, n.L)
  // Fraction of a bead's projected disc covered by its saturated highlight: 16 px of a 1.8 mm
  // bead's ~84 px disc at 5.76 px/mm (paper, step 4).
  double highlightAreaFraction = 0.135;
  double highlightEdge_deg = 3.0;  // half-width of the highlight's soft edge, degrees of normal
  double highlightGain = 1.6;      // highlight radiance / full scale: > 1 saturates the sensor
  double glossStrength = 0.10;     // broad weak sheen around the highlight (below saturation)
  double psfSigma_px = 0.5;        // lens blur (Gaussian) before the sensor clips; 0 = none
  double depthFalloff_m = 0.5e-3;  // brightness x exp(-gap / depthFalloff_m), gap = distance
                                   // between a bead's front and the front plate
  double colourJitter = 0.04;      // per-bead relative brightness spread (glass is not uniform)

  // Camera imperfections, all off by default.
  double noiseSigma = 0.0;             // Gaussian noise on every channel, gray levels
  double illuminationGradient = 0.0;   // brightness 1 + g/2 at the top, 1 - g/2 at the bottom
  double vignette = 0.0;               // brightness drops by this fraction at the drum rim
  std::uint64_t seed = 1;
  int supersampling = 3;               // n x n samples per pixel on bead edges (1-8)
};

// Where the drum sits in the picture and the metres-to-pixels scale (image y points down).
struct PhotoFrame {
  double centreX_px = 0, centreY_px = 0, drumRadius_px = 0;
  double pxPerMetre = 0;
  double toPxX(double x_m) const { return centreX_px + x_m * pxPerMetre; }
  double toPxY(double y_m) const { return centreY_px - y_m * pxPerMetre; }
};

// Resolves the defaults of `options` for a drum of drumRadius_m. Throws std::invalid_argument
// for a non-positive drum radius or picture size, or a drum circle not inside the picture.
PhotoFrame photoFrame(const PhotoOptions& options, double drumRadius_m);

// Renders the beads (centres position_m with z along the drum axis, radius_m, isSmall 1 for the
// small species) seen from +z through the front plate at z = frontPlateZ_m. Pass the beads
// touching or near the front plate; deeper ones only cost time. Returns an RGB image.
// Throws std::invalid_argument for spans of different sizes or invalid options, naming them.
Image renderPhoto(std::span<const Eigen::Vector3d> position_m, std::span<const double> radius_m,
                  std::span<const std::uint8_t> isSmall, double drumRadius_m,
                  double frontPlateZ_m, const PhotoOptions& options = {});

}  // namespace drumseg::render
