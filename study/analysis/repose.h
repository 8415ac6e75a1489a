// Dynamic angle of repose of one frame: the free surface (top of the bed along the chord) and a
// straight-line fit over its central part.
//
// Sign convention: the drum turns counter-clockwise seen from the front (+z), the bed rises on
// the +x side, and the angle is that of the fitted surface line y(x) against +x: positive when
// the surface rises towards +x (paper, 2 rpm: 34.5 degrees experiment, 33.5 simulation).
//
// Method (iterated, so the columns end up perpendicular to the surface):
//  1. In a frame rotated by the current estimate theta (u along the surface, w along its upward
//     normal), cut u into columns of width binWidth_m and take in each column the top of the
//     highest bead, w + d/2, that is not airborne: walking down from the top, the first bead
//     from which the next `chain` beads below it in the column follow each other with gaps
//     below maxGap_m (beads thrown above the bed in cascading/cataracting are skipped; a column
//     without such a chain among its 16 highest beads is left out).
//  2. Fit w = a + b u (least squares on the chosen beads' (u, w + d/2)) over the central part of
//     the chord, |u| <= centralFraction * half chord, where the chord is the current line cut
//     by the drum circle (first pass: |u| <= centralFraction * R / 2, with theta = 0).
//  3. theta += atan(b); repeat until |atan b| < 1e-7 rad or `iterations` passes.
// The one ruler of the repose angle: the simulation's frames (analysis) and a photo's detected
// beads (study/imaging/photo_surface.h) are both measured by reposeAngle, a frame with
// reposeParamsForDrum and a photo's one visible layer with reposeParamsForFrontLayer.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace drumseg::analysis {

struct ReposeParams {
  double binWidth_m = 0.004;     // column width along the surface, > 0
  double centralFraction = 0.6;  // share of the chord used for the fit, (0, 1]
  double maxGap_m = 0.002;       // a bead this far above the next lower one counts as airborne
  int iterations = 6;            // at most this many refinement passes, >= 1
  int chain = 3;                 // beads below the surface bead that must be dense, [0, 15]
};

struct ReposeResult {
  double angle_deg = 0;      // surface angle, positive = rising towards +x; NaN if no fit
  double intercept_m = 0;    // height of the fitted line at x = 0 (y = tan(angle) x + intercept)
  double distance_m = 0;     // signed distance from the drum centre to the line along its upward
                             // normal (> 0: the surface lies above the centre)
  double rmsResidual_m = 0;  // RMS distance of the surface points from the line
  int binsUsed = 0;          // columns in the final fit (< 3: no fit, angle NaN)
  // The free-surface profile of the last pass: each column's surface point (the top of its
  // highest bead that is not airborne), over the whole chord, in drum coordinates (m), in the
  // order of the columns along the surface.
  std::vector<Eigen::Vector2d> profile_m;
};

// The parameters the analysis uses in a drum of radius R: columns R/25 wide, 1 to 4 mm.
ReposeParams reposeParamsForDrum(double drumRadius_m);

// The same ruler for the beads of the front layer only, as a photo shows them (the detections
// of study/imaging/photo_surface.h): reposeParamsForDrum's columns and fit, and a bead counts as
// airborne only when it lies more than two big diameters above the next one below it. A
// frame's beads over the whole drum length fill a column densely; one layer of them leaves
// gaps up to about a big diameter, and a detector that misses one bead (a small one between two
// big ones: 1.8 + 0.85 mm) makes them that much wider, so the frame's 2 mm would read beads
// resting on the bed as airborne and the surface a few beads too low. Two big diameters allow
// one missed bead of either size. Measured by the bead-body method on the 15 looks of
// docs/photo_validation.md: with the frame's 2 mm (1.1 big diameters) the ring lamp's picture
// read 3.8 deg off and the noisy and JPEG ones 1.0-1.2 deg; 1.5 big diameters 1.2 deg off under
// the ring and 7.8 deg on the gray look; 1.75 0.8 deg; 2 to 4 every look within 0.36 deg.
ReposeParams reposeParamsForFrontLayer(double drumRadius_m, double bigDiameter_m);

// xy: bead centres on the cross-section; diameter_m: bead diameters. Throws std::invalid_argument
// for mismatched sizes or parameters out of range.
ReposeResult reposeAngle(std::span<const Eigen::Vector2d> xy, std::span<const double> diameter_m,
                         double drumRadius_m, const ReposeParams& params = {});

}  // namespace drumseg::analysis
