// Transverse flow regime of a run measured from its own frames (positions and velocities), after
// the descriptions of Henein, Brimacombe & Watkinson (1983), Metall. Trans. B 14, 191-205, and
// Mellmann (2001), Powder Technol. 118, 251-270 ("The transverse motion of solids in rotating
// cylinders"), not from the Froude number:
//   slumping      intermittent avalanches, the bed at rest relative to the drum between them;
//   rolling       continuous flow down a flat free surface;
//   cascading     continuous flow down a curved (kidney- or S-shaped) surface;
//   cataracting   a measurable share of beads in free flight, thrown off the bed;
//   centrifuging  the bed carried round by the wall, over the top of the drum.
// (Sliding and surging, Mellmann's slipping-wall regimes, are not distinguished: the paper's
// rough cylinder wall prevents them.)
//
// Conventions (DESIGN.md, engine/params.h): drum axis +z through the origin, gravity along -y,
// the drum turns counter-clockwise seen from +z at omega_radps > 0, so the solid-body velocity is
// omega ez x r = omega (-y, x, 0): the bottom wall moves towards +x, the bed rises on the +x side
// and the wall carries beads over the top towards -x.
//
// Per frame (measureRegimeFrame), with N beads, s = the smallest bead diameter in the frame and
// v_rel = v - omega ez x r the velocity relative to the solid-body rotation of the drum:
//   airborne  share of beads in free flight: no other bead and not the cylinder wall within a
//             surface-to-surface gap of `gap_m` (default s, one small-bead diameter). In a dense
//             bed, even a flowing one, a bead's nearest neighbour is a fraction of a diameter
//             away, so a bead one small diameter clear of everything is flying. The faceplates
//             are not counted: in a quasi-2D drum a flying bead may graze one. 3D cell list.
//   flowing   share of beads with |v_rel| > vFlow = max(|omega| R, 0.1 sqrt(g s)). |omega| R
//             is the wall speed: a bead moving relative to the drum faster than the wall itself
//             moves is not carried with the bed (mass balance puts the active layer's mean
//             speed at ~ omega R^2 / (2 delta) >> omega R for a layer of depth delta << R). The
//             floor 0.1 sqrt(g s) (the speed of a fall of s / 200) keeps the elastic rattling of
//             a bed at rest out of "flowing" in a very slow drum.
//   carried   share of all beads that the wall carries over the top: in the quadrant past the
//             top (x < 0, y > 0), not airborne and |v_rel| <= vFlow. A bed that is not
//             centrifuging lies on the rising (+x) side, so this quadrant holds only flying or
//             flowing beads; a fully centrifuged ring puts a quarter of the beads there. (The
//             share of co-rotating beads at y > 0 alone would count the passive wedge of any
//             steep bed, theta / 180 deg of a half-filled drum: 20-30 % at 35-55 deg.)
//   bend      how curved the free surface is. The frame is rotated by its repose angle
//             (reposeAngle, repose.h: u along the surface, w along its upward normal); the part
//             |u| <= chordFraction * half chord is cut into columns of width binWidth_m (default
//             the mean bead diameter: one surface bead per column) and in each column the top
//             (w + d/2) of the highest bead that is not airborne is a surface point; the points
//             are split into the lower, middle and upper third along u and a straight line is
//             fitted to each (least squares, >= 3 points). thirdAngle_deg are their angles in
//             the lab (same sign as the repose angle), thirdAngleSE_deg their standard errors
//             from the fit residuals (bead roughness over a third of the chord), and
//             bend_deg = max - min of the three angles: ~0 for a flat surface, large for an S
//             (steep middle) or a kidney (steep top, flat toe). NaN when a third has < 3 points
//             or the repose fit fails.
//
// Per run (classifyRegime, over the steady-state frames the caller passes): the means of
// airborne, flowing and carried; restFraction = share of frames with flowing < restFlowingMax;
// the run's bend = max - min of the frame-mean third angles, with its noise
// sqrt(SE_max^2 + SE_min^2) of the two thirds concerned; the SE of a mean angle is the larger of
// sqrt(sum of the frames' fit SE^2) / frames (bead roughness) and, with >= 3 frames, the
// standard deviation between frames / sqrt(frames) (the surface's own fluctuations; in the
// reduced runs it is ~2x the roughness term). Averaging the angles before taking the spread lets
// the noise average out; the mean of the per-frame spreads would keep a positive bias of about
// 1.7 per-frame SE. Decision, in this order:
//   omega == 0                                       static
//   carried       > carriedMin (0.125)               centrifuging: at least half a fully
//                                                    centrifuged ring (a quarter of the beads
//                                                    in the quadrant past the top).
//   free flight   > freeFlightMin                    cataracting, for a run with a burst (free_flight.h):
//                                                    more beads in ballistic flight than one layer
//                                                    on the free surface holds (surfaceLayerShare).
//                                                    The gap rule below measured dilution, not
//                                                    flight (a suspension at solid fraction 0.1
//                                                    has ~3.5 % of beads a diameter clear).
//   airborne      > airborneMin (0.01)               cataracting, for a run without a burst (the gap
//                                                    rule): a dense flowing surface (rolling,
//                                                    cascading) shows only the odd saltating bead;
//                                                    a curtain thrown off the shoulder keeps
//                                                    several % of the beads in flight (flight
//                                                    time ~ sqrt(2R/g) against a circulation time
//                                                    ~ a fraction of a revolution). 1 % is one
//                                                    bead in a hundred, well above saltation.
//   restFraction  > restFractionMin (0.2)            slumping. A frame is at rest when fewer than
//                                                    restFlowingMax (1 %) of the beads flow: below
//                                                    half of one bead layer along the chord of the
//                                                    paper's drum (4 d / (pi R) ~ 2 %), while a
//                                                    continuous flow moves several layers.
//                                                    Frames come only 12-20 per revolution, so
//                                                    avalanches are not resolved in time and no
//                                                    angle time series is used: randomly phased
//                                                    frames show the bed at rest for the share of
//                                                    the time it is at rest. A fifth of the frames
//                                                    (>= 3 of a 12-frame window) is evidence, not
//                                                    one stray frame; a continuous flow gives 0.
//   bend - z * noise > bendMin_deg (5)               cascading: curved beyond 5 deg with 95 %
//                                                    confidence (z = bendNoiseFactor = 1.96). A
//                                                    slope change under 5 deg along the chord is
//                                                    not seen as a curved surface (a visual
//                                                    judgement, not a sourced number).
//   bend + z * noise < bendMin_deg                   rolling: flat within 5 deg, resolved.
//   otherwise                                        "rolling or cascading": the surface's shape
//                                                    is not resolved. A drum of few beads per
//                                                    third of the chord (the reduced study's
//                                                    30 mm drum: bends of 4-14 deg with noises of
//                                                    2-3 deg at 2-16 paper rpm) lands here; the
//                                                    former rule (bend > max(5, 3 noise)) split
//                                                    those runs by noise, labelling 2 rpm
//                                                    cascading and 16 rpm rolling.
// With no frames or no velocities the regime is "unknown" (the caller's case for the latter).
#pragma once

#include <array>
#include <limits>
#include <span>
#include <string>

#include <Eigen/Core>

#include "study/analysis/repose.h"

namespace drumseg::analysis {

struct RegimeMeasureParams {
  double gap_m = 0;              // free-flight gap; 0: the smallest bead diameter of the frame
  double gravity_mps2 = 9.81;    // > 0, along -y
  double restSpeedFactor = 0.1;  // flow-speed floor, in units of sqrt(g s), >= 0
  double chordFraction = 0.9;    // share of the chord used for the bend, (0, 1]
  double binWidth_m = 0;         // surface columns for the bend; 0: the mean bead diameter
  ReposeParams repose;           // surface orientation (reposeAngle) for the bend
};

struct RegimeFrame {
  double airborne = 0;  // share of beads in free flight
  double flowing = 0;   // share of beads moving relative to the drum faster than vFlow
  double carried = 0;   // share of beads co-rotating in the quadrant past the top
  double bend_deg = 0;  // max - min of thirdAngle_deg; NaN if a third has no fit
  std::array<double, 3> thirdAngle_deg{};    // lower, middle, upper third of the chord
  std::array<double, 3> thirdAngleSE_deg{};  // their standard errors from the fit residuals
  double flowSpeed_mps = 0;                  // vFlow used
  int surfacePoints = 0;                     // surface points in the three fits together
};

// positions/velocities [N] (m, m/s), diameter_m [N]. Throws std::invalid_argument naming the
// argument for mismatched sizes, drumRadius_m <= 0, a non-finite omega_radps or parameters out of
// range. An empty frame gives NaN measures.
RegimeFrame measureRegimeFrame(std::span<const Eigen::Vector3d> position,
                               std::span<const Eigen::Vector3d> velocity,
                               std::span<const double> diameter_m, double drumRadius_m,
                               double omega_radps, const RegimeMeasureParams& params = {});

struct RegimeCriteria {
  double carriedMin = 0.125;     // centrifuging above
  double airborneMin = 0.01;     // cataracting above (the gap rule, without a burst)
  // Cataracting above this ballistic share over the burst: the bed's surfaceLayerShare
  // (free_flight.h), which the caller computes; needed only with a free-flight fraction.
  double freeFlightMin = std::numeric_limits<double>::quiet_NaN();
  double restFlowingMax = 0.01;  // a frame with flowing below this is at rest
  double restFractionMin = 0.2;  // slumping above
  double bendMin_deg = 5.0;       // cascading above this, rolling below it ...
  double bendNoiseFactor = 1.96;  // ... by this many standard errors of the bend (95 %)
};

struct RegimeResult {
  std::string regime;            // static, slumping, rolling, cascading, "rolling or cascading"
                                 // (shape not resolved), cataracting, centrifuging, or unknown
  double airborne = 0, flowing = 0, carried = 0;  // means over the frames
  double restFraction = 0;       // share of frames at rest
  double bend_deg = 0;           // max - min of the frame-mean third angles; NaN: no surface
  double bendNoise_deg = 0;      // its standard error
  std::array<double, 3> thirdAngle_deg{};  // frame means, lower, middle, upper
  int frames = 0;                // frames used
  int bendFrames = 0;            // frames with all three third fits
  double freeFlight = 0;         // ballistic share over the burst (free_flight.h); NaN: none
  bool fromFreeFlight = false;   // cataracting was decided on it, not on the gap rule
};

// Throws std::invalid_argument for a non-finite omega_radps or criteria out of range.
// freeFlightFraction: the ballistic share over the run's burst (free_flight.h); when finite it
// decides cataracting in place of the gap rule's airborne share.
RegimeResult classifyRegime(std::span<const RegimeFrame> frames, double omega_radps,
                            const RegimeCriteria& criteria = {},
                            double freeFlightFraction = std::numeric_limits<double>::quiet_NaN());

}  // namespace drumseg::analysis
