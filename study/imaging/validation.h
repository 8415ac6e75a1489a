// Validation of the bright-spot method on a bed whose truth we know, as the paper did on 19
// sub-images of 150x150 px (seed, "Experimental method": recognition 99.55% big, 99.29% small,
// small-particle concentration error 1.74%, index error 0.87%).
//
// The bed (a simulation frame) is rendered photo-like (render/photo.h), the bright spots are
// detected (bright_spots.h), and detections are matched to the beads THE CAMERA SEES: those
// whose front is within `visible.tolerance_m` (0.35 mm) of the front plate
// (analysis::frontLayerMask with that rule). A camera sees beads a few tenths of a mm behind the
// plate as well as those touching it (a settled DEM bed has about one such bead for every four
// touching ones), so the recognition truth is this visible layer, while the index is compared
// with the simulation's surface index on its own layer rule (`surface`, 0.1 mm by default):
//   matching: every (detection, visible bead) pair closer than matchRadiusFactor x the bead's
//   radius, taken in order of increasing distance, each detection and bead used once.
//   recognised: a visible bead matched by a detection of its own class.
//   recognition rate (ours) = recognised / visible beads of that species;
//   count rate (the paper's 1540 -> 1547 = 99.55%) = 1 - |detected - true| / true.
//   small concentration c = Ns ds^3 / (Ns ds^3 + Nb db^3) with the nominal diameters of
//   ImageMixingOptions for truth and image alike (so only the counts differ);
//   concentration error = |c_image - c_true| / c_true.
//   index error = |M_image - M_surface|, M_surface = analysis::bulkAndSurfaceMixing(...).surface
//   on the same grid, with dSmallRef = the mean small diameter of the bed; also against the
//   same index of the visible layer (the method's own error, without the layer definitions'
//   difference).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "render/photo.h"
#include "study/analysis/mixing.h"
#include "study/imaging/bright_spots.h"

namespace drumseg::imaging {

struct PhotoValidationOptions {
  render::PhotoOptions photo;        // picture size, noise, illumination, seed
  SpotOptions spots;                 // used as given unless calibrate
  bool calibrate = false;            // pick the thresholds from one sub-image first
  int calibrationSize_px = 150;      // the paper's sub-image size
  ImageMixingOptions mixing;         // nominal diameters and the grid (drumRadius_m is the bed's)
  analysis::SurfaceLayerRule surface;            // layer of the particle-based surface index
  // Layer the camera sees, the recognition truth. 0.35 mm: with the renderer's dimming
  // exp(-gap / 0.5 mm), a small bead's highlight drops below the default threshold about there
  // (on a DEM-settled bed, 0.35 mm gave the fewest unmatched detections and missed beads).
  analysis::SurfaceLayerRule visible{3.5e-4};
  double renderDepth_m = 3e-3;       // beads whose front is deeper behind the plate are not drawn
  double matchRadiusFactor = 1.0;    // detection within this x bead radius of its centre
  int subImages = 19;
  int subImageSize_px = 150;
  int subImageMinBeads = 20;         // a sub-image must hold this many front beads
  std::uint64_t subImageSeed = 19;
};

struct RecognitionCounts {
  int trueBig = 0, trueSmall = 0;              // visible beads
  int detectedBig = 0, detectedSmall = 0;
  int recognisedBig = 0, recognisedSmall = 0;  // matched with the right class
  int bigSeenAsSmall = 0, smallSeenAsBig = 0;  // matched with the wrong class
  int unmatchedDetections = 0;                 // false positives (deeper beads, split spots)
  double bigRecognition() const;   // recognisedBig / trueBig
  double smallRecognition() const;
  double bigCountRate() const;     // 1 - |detectedBig - trueBig| / trueBig (the paper's)
  double smallCountRate() const;
};

// t += c, field by field (pooling windows or pictures).
void addCounts(RecognitionCounts& t, const RecognitionCounts& c);

struct PhotoValidation {
  DrumCircle drum;                 // where the drum is in the picture (known from the render)
  SpotOptions spotsUsed;           // as given or calibrated
  int calibrationX_px = -1, calibrationY_px = -1;  // calibration window, when calibrated
  RecognitionCounts whole;         // the whole picture
  double smallConcentrationTrue = 0, smallConcentrationImage = 0;
  double smallConcentrationError = 0;   // relative
  analysis::MixingResult imageIndex;    // from the detections
  analysis::MixingResult surfaceIndex;  // particle-based, surface layer (options.surface)
  int surfaceLayerBeads = 0;            // beads in that layer (visible ones: whole.true*)
  // The same index over the visible layer: what the image can at best give.
  analysis::MixingResult visibleIndex;
  double visibleIndexError = 0;         // |M_image - M_visible|
  double indexError = 0;                // |M_image - M_surface|, weighted Lacey
  double indexRelativeError = 0;        // indexError / M_surface (relativeIndexError)
  // The random sub-images (paper: 19 of 150x150 px), totals over them.
  int subImagesUsed = 0;
  RecognitionCounts subImageTotals;
  double subImageMeanConcentrationError = 0;  // mean over sub-images of the relative error
  std::vector<std::array<int, 2>> subImageCorners;  // upper-left corners, px
  int subImageSize_px = 0;
  render::Image photo;                   // the render
  std::vector<Detection> detections;
  std::vector<std::array<double, 2>> notRecognised_px;  // visible beads missed or misclassified
};

// The pieces of a validation, shared with the POV-Ray validation (photo_validate.h).

// A bead the camera sees, in pixels; `match` is the index of its detection after matching.
struct TrueBead {
  double x_px = 0, y_px = 0, radius_px = 0;
  bool small = false;
  int match = -1;
};

// Every (detection, bead) pair closer than matchRadiusFactor x the bead's radius, taken in
// order of increasing distance, each used once. Sets beads[b].match; returns, per detection,
// its bead (-1: unmatched).
std::vector<int> matchDetections(std::vector<TrueBead>& beads,
                                 std::span<const Detection> detections, double matchRadiusFactor,
                                 int width_px, int height_px);

// Counts over the window [x0, x1) x [y0, y1) of the picture (beads and detections by position).
RecognitionCounts countInWindow(std::span<const TrueBead> beads,
                                std::span<const Detection> detections,
                                std::span<const int> detectionMatch, double x0, double y0,
                                double x1, double y1);

// Small-particle volume fraction from counts, with the nominal diameters of `mixing`.
double smallConcentration(int nSmall, int nBig, const ImageMixingOptions& mixing);

// The small concentration cell by cell on the mixing index's own grid (mixing.grid: cells of
// cellSize_m, corner at (-R - offsetX_m, -R - offsetY_m)), from the visible beads' counts and
// from the detections' counts, both with the nominal diameters (as smallConcentration: only the
// counts differ), each placed by its pixel position through the drum circle. The cells used are
// those where the visible beads give at least grid.minOccupancy equivalent small beads (the
// index's own rule). Why beside |M_img - M_vis| / M_vis: M is the weighted spread of these cells'
// concentrations about their mean, so |M_img - M_vis| <= rms below (triangle inequality, the
// same weights and mean) and a relative error of M is ill-conditioned where M is near its floor
// (a nearly random bed); the cells' own error is not.
struct CellConcentrationError {
  int cells = 0;
  double meanRelative = 0;  // mean over the cells of |c_img - c_vis| / c_vis (NaN: no cell)
  double rms = 0;           // sqrt(sum k (c_img - c_vis)^2 / sum k), k: the cell's visible
                            //   equivalents; in the units of M (NaN: no cell)
};
CellConcentrationError cellConcentrationError(std::span<const TrueBead> beads,
                                              std::span<const Detection> detections,
                                              const DrumCircle& drum,
                                              const ImageMixingOptions& mixing);

// Random square windows inside the drum circle (shrunk by margin_px) holding at least minBeads
// true beads, drawn with a fixed seed: at least `count` of them, and more (up to maxCount)
// until the totals reach minBig true big and minSmall true small beads; non-overlapping when
// asked. Fills the sub-image fields of `into` (corners, totals, mean concentration error).
struct SubImageRule {
  int count = 19, maxCount = 19, size_px = 150, minBeads = 20;
  int minBig = 0, minSmall = 0;
  bool nonOverlapping = false;
  std::uint64_t seed = 19;
};
void drawSubImages(std::span<const TrueBead> beads, std::span<const Detection> detections,
                   std::span<const int> detectionMatch, const DrumCircle& drum, double margin_px,
                   int width_px, int height_px, const SubImageRule& rule,
                   const ImageMixingOptions& mixing, PhotoValidation& into);

// Calibration as a user does it on one size x size sub-image of the bed: the windows inside the
// drum (steps of size/2) ranked by the share of pixels at gray >= 100 (Covered: beads brighter
// than the back plate, as render/photo.h draws them) or by the spread of their gray values
// (Texture: a bed of beads against a smooth plate, whatever the exposure), the first of the best
// 20 that calibrates. Throws std::runtime_error with the last calibration's message.
struct CalibrationWindow {
  Calibration calibration;
  int x0 = -1, y0 = -1;
};
enum class WindowRank { Covered, Texture };
CalibrationWindow calibrateOnBedWindow(const GrayImage& gray, const DrumCircle& drum, int size,
                                       const SpotOptions& base,
                                       WindowRank rank = WindowRank::Covered);

// error / truth; 0 where the truth is 0 and NaN where either is undefined (an index with no
// qualifying cell), never 0 for an index that could not be compared.
double relativeIndexError(double error, double truth);

// position_m: 3D centres (z along the drum axis, front plate at +drumLength_m / 2); diameter_m;
// isSmall: 1 for the small species. Throws std::invalid_argument for mismatched sizes or when
// the bed has no visible bead of some species.
PhotoValidation validatePhotoMethod(std::span<const Eigen::Vector3d> position_m,
                                    std::span<const double> diameter_m,
                                    std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                    double drumLength_m, const PhotoValidationOptions& options);

// Figure-ready annotated picture of a validation: the render with detections marked by class
// (annotate(): big cyan rings, small red plus, drum circle green), visible beads that were not
// recognised (missed or wrong class) marked with a yellow cross, and the sub-image windows framed
// in white.
render::Image validationFigure(const PhotoValidation& validation);

// The w x h px window at (x0, y0) of `in` (RGB), enlarged scale x by pixel replication (the
// docs' crops of annotated pictures); pixels outside `in` repeat its edge.
render::Image cropEnlarged(const render::Image& in, int x0, int y0, int w, int h, int scale);

}  // namespace drumseg::imaging
