// The bead-body method (`drumseg photo --method bead-body`): beads located by their bodies, not
// by their glints, as the field's particle finders do (Laplacian-of-Gaussian blob detection at
// the particle size, trackpy's Crocker-Grier locate), and classified by size and, where the
// picture has colour, by the two classes' colours (bead_colours.h).
//
//  1. Inside the drum circle (shrunk by maskMargin_px), saturated areas larger than
//     glareAreaFactor x a big bead's disc are reflections (of the lamp off the front plate, of
//     the rim): no bead is looked for within two big radii of them (the LoG's reach).
//     Beads are looked for in the bed only: where the picture is coloured (with class colours)
//     or busy at the beads' scale (gray: 3x the calmest tenth of the drum, where its busiest
//     tenth is 3x busier; else the whole drum).
//  2. Illumination is divided out: each pixel's gray over the local mean (Gaussian of
//     illuminationSigmaFactor x the big radius, normalised inside the mask), then clipped at
//     the body level (the bodyPercentile of the pixels 5% above their local mean: bodies, and the
//     few glints above them), so a glint is no brighter than the body it sits on; outside the
//     drum the local mean, so that the mask's edge is no blob.
//  3. With class colours: each class's image is that body image weighted by how much the pixel's
//     chroma (CIE a*b*, smoothed over 0.4 small radii against chroma noise) is of that class (0
//     at the other class's colour and at gray pixels: gaps, glints), so a neighbour of the
//     other class counts as a gap.
//  4. Each class's image filtered by the scale-normalised Laplacian of Gaussian at sigma =
//     r / sqrt(2) (r = sizeFactor, for the small beads smallSizeFactor, x the apparent radius),
//     the scale at which a disc of radius r
//     gives its largest response
//     (2/e x its contrast); local maxima within peakRadiusFactor x r, above minContrast
//     (in units of the normalised body image), refined to sub-pixel by a parabola.
//  5. The candidates of both classes, strongest (relative to 2/e) first, each kept unless its
//     centre lies within overlapFactor x (r_i + r_j) of one kept before, or inside its disc
//     (0.9 x the larger apparent radius): no two visible beads overlap that much, and the
//     small-scale maxima that ring the inside of a big bead's edge go. Without colours a big
//     candidate must also respond more at the big scale than at the small one; with colours its
//     centre must have its class's hue (CIE a*b* hue angle nearer its class's than the other's):
//     a big bead's rim dimmed against a gap keeps its hue but moves towards gray, which the
//     shares of step 3 read as partly the less saturated class's colour, and the small scale
//     found maxima there. Without colours both scales use sizeFactor (the size test compares
//     the two responses, each matched to its class's disc).
// Radii come from the drum's scale and the nominal diameters (bodyRadiiForDrum).
#pragma once

#include <span>
#include <vector>

#include "render/image_io.h"
#include "study/imaging/bright_spots.h"

namespace drumseg::imaging {

// The two classes' colours in CIE a*b* (Lab of sRGB, a* and b* in [-128, 127]), learnt on a
// window of the bed (bead_colours.h). valid = false: a gray picture, or classes of one colour.
struct ClassColours {
  bool valid = false;
  double bigA = 0, bigB = 0, smallA = 0, smallB = 0;
  double separation = 0;  // distance of the two means over their pooled spread (Fisher)
};

struct BodyOptions {
  double bigRadius_px = 0, smallRadius_px = 0;  // apparent bead radii, px (> 0)
  double maskMargin_px = 2.0;         // pixels this close inside the drum circle are masked
  int saturatedGray = 250;            // a pixel of this gray or more is saturated
  double glareAreaFactor = 1.5;       // saturated areas above this x pi r_big^2: reflections
  double illuminationSigmaFactor = 4; // the local mean's Gaussian, x r_big
  double bodyPercentile = 0.85;       // of the pixels above their local mean: the body level
  // The LoG scale and the spacing use this share of the apparent radius: in a packed bed the
  // part of a bead that shows between its neighbours is smaller than its disc. sizeFactor for
  // the big beads, smallSizeFactor for the small ones, which sit in the big ones' gaps and behind
  // them (both tuned on the first look of docs/photo_validation.md, the other looks held out:
  // 1.0 lost a tenth of the small beads; a small factor of 0.75 instead of 0.85 recognises 2.8
  // points more of them there, 0.65 another 1.6 at 77 more false detections).
  double sizeFactor = 0.85;
  double smallSizeFactor = 0.75;
  double minContrast = 0.12;          // a body's LoG response, in units of the clipped level
  double peakRadiusFactor = 0.4;      // local maxima within this x r
  double overlapFactor = 0.5;         // two kept beads' centres at least this x (r_i + r_j)
};

// The apparent radii of the nominal diameters (m) at the drum's scale, s = r_px / R.
BodyOptions bodyRadiiForDrum(const DrumCircle& drum, double drumRadius_m, double bigDiameter_m,
                             double smallDiameter_m, BodyOptions options = {});

// Throws std::invalid_argument naming the field for an option out of range.
void checkBodyOptions(const BodyOptions& options);

// What the detector saw besides the beads: for the confidence check and the summary.
struct BodyDiagnostics {
  int glareAreas = 0;          // saturated areas rejected as reflections
  long glarePixels = 0;        // their pixels
  int ambiguous = 0;           // detections whose size or colour is ambiguous
};

// Steps 1-5. Detection: centre (sub-pixel), class, area_px = the class's disc area, peakGray =
// the body's gray at the centre, ambiguous set where the size (without colours) or the colour
// (with) is near the boundary between the classes. Deterministic, in raster order.
std::vector<Detection> detectBeadBodies(const render::Image& image, const DrumCircle& drum,
                                        const BodyOptions& options, const ClassColours& colours,
                                        BodyDiagnostics* diagnostics = nullptr);

// How a colour class's image (step 3's body image weighted by the class's colour share)
// responds at the big and at the small scale: the mean of its local maxima above minContrast
// (step 4). The class whose beads are big responds relatively more at the big scale
// (learnClassColours tells the classes apart by it).
struct ScaleResponse {
  double big = 0, small = 0;
};
ScaleResponse classScaleResponse(const render::Image& image, const DrumCircle& drum,
                                 const BodyOptions& options, const ClassColours& colours,
                                 BeadClass colourClass);

}  // namespace drumseg::imaging
