// The bright-spot method validated on POV-Ray photos (povray_photo.h), as the paper validated
// it on 19 sub-images of 150x150 px of real photos (seed, "Experimental method": 1540 big and
// 5234 small beads, count rates 99.55% / 99.29%, small-concentration error 1.74%, index error
// 0.87%).
//
// The method runs as a user runs it on a photo: the drum found from its rim (detectDrum), the
// threshold and size classes calibrated on one 150x150 sub-image of the bed
// (calibrateOnBedWindow), the same detector (detectBrightSpots). Nothing of the render is
// handed over. The truth is what the camera sees (visibility.h: primary rays hit the bead first
// over at least half of its disc), at each bead's apparent centre through the front plate.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "study/analysis/mixing.h"
#include "study/imaging/bright_spots.h"
#include "study/imaging/camera_effects.h"
#include "study/imaging/photo_method.h"
#include "study/imaging/reading_check.h"
#include "study/imaging/povray_photo.h"
#include "study/imaging/validation.h"

namespace drumseg::imaging {

struct PhotoValidateOptions {
  PhotoMethod method = PhotoMethod::BrightSpot;  // the method scored
  // Set: the drum circle a user gives (--drum) instead of the one found from the rim.
  std::optional<DrumCircle> givenDrum;
  double minVisibleFraction = 0.5;   // visible: hit first over this share of the disc
  // A settled bed is at rest: for the motion-blur sweep it is turned as a solid body at this
  // drum speed (the paper's 56 rpm: up to 0.59 m/s at the wall, as its plug region moves).
  double restingBedRpm = 56;
  int calibrationSize_px = 150;      // the paper's sub-image
  SubImageRule subImages{19, 200, 150, 20, 1500, 5000, true, 19};
  double matchRadiusFactor = 1.0;    // a detection within one bead radius of the centre
  ImageMixingOptions mixing;         // nominal diameters, grid (drumRadius_m: the frame's)
  analysis::SurfaceLayerRule surface;  // the simulation's surface layer (0.1 mm)
};

// The method on one picture, as a user runs it: the drum found from the rim, then `drumseg
// photo`'s default reading of that method (bright-spot: default_reading.h; bead-body:
// body_reading.h with mixing's drum radius and nominal diameters) and its confidence check.
// `failure` is set (and the rest empty) when the drum cannot be found: that is a result, not an
// error.
struct MethodRun {
  PhotoMethod method = PhotoMethod::BrightSpot;
  DrumCircle drum;
  SpotOptions spots;   // bright-spot's threshold and classes
  std::string origin;  // where threshold and classes came from (the reading's printed words)
  int calibrationX_px = -1, calibrationY_px = -1;  // -1: no calibration window was used
  std::vector<Detection> detections;
  ReadingCheck check;
  std::string failure;
};
MethodRun runMethodAsUser(const render::Image& picture, int calibrationSize_px,
                          PhotoMethod method = PhotoMethod::BrightSpot,
                          const ImageMixingOptions& mixing = {},
                          const std::optional<DrumCircle>& givenDrum = std::nullopt);

// The truth of a POV-Ray photo: its visible beads at their apparent centres.
std::vector<TrueBead> visibleBeads(const PovrayPhoto& photo, const BedFrame& frame,
                                   double minVisibleFraction);

// One picture scored against the truth: the paper's table (PhotoValidation's whole-picture and
// sub-image fields, the index errors) for a method run.
struct ScoredPhoto {
  MethodRun method;
  PhotoValidation table;       // photo and drum fields: the method's
  double visibleIndexRelativeError = 0;
  // Beside that relative error, two better-conditioned measures of the index (a settled bed's M
  // is near its floor, where a relative error of M is ill-conditioned): the cell-by-cell small
  // concentration error on the index's own grid (validation.h), and the floor itself, M of the
  // visible beads with their classes (diameter and species together) shuffled among their
  // positions, mean and standard deviation over kShuffles shuffles of a fixed seed: an
  // |M_img - M_vis| within the floor's deviation is within what chance alone puts into M.
  static constexpr int kShuffles = 16;
  CellConcentrationError cells;
  double shuffledIndexMean = 0, shuffledIndexSd = 0;
  double drumCentreError_px = 0, drumRadiusError_px = 0;  // against the camera's own circle
};
ScoredPhoto scorePhoto(const render::Image& picture, const PovrayPhoto& photo,
                       const BedFrame& frame, const PhotoValidateOptions& options);

// A photo and the frame it shows: one tile of the validation sample.
struct PhotoTile {
  const PovrayPhoto* photo = nullptr;
  const BedFrame* frame = nullptr;
};

// Several photos scored as one sample, as the paper pooled its 19 sub-images: counts summed over
// tiles (whole pictures and sub-images), the concentration errors of the pooled counts and over
// every sub-image of every tile, the index errors per tile (each picture has its own index).
struct PooledScore {
  RecognitionCounts whole, subImages;
  int subImagesUsed = 0;
  double smallConcentrationError = 0;          // pooled whole-picture counts
  double subImageMeanConcentrationError = 0;   // mean over all sub-images
  double meanVisibleIndexRelativeError = 0;    // mean over tiles of |M_img - M_vis| / M_vis
  double meanVisibleIndexError = 0;            // mean over tiles of |M_img - M_vis|
  double maxVisibleIndexRelativeError = 0;
  double meanSurfaceIndexRelativeError = 0;    // mean over tiles of |M_img - M_surface| / M_surface
};
PooledScore poolScores(std::span<const ScoredPhoto> scores, const ImageMixingOptions& mixing);

// Sets every velocity to a solid-body rotation at rpm (counter-clockwise seen through the front
// plate, as the runs turn): a settled bed's residual velocities (mm/s) blur nothing.
void turnAsSolidBody(BedFrame& frame, double rpm);

// One point of a robustness curve: an effect's parameter, the pictures made with it, their
// pooled score.
struct RobustnessPoint {
  std::string effect;   // noise, defocus, gradient, jpeg, shutter
  double parameter = 0;
  double bigRecognition = 0, smallRecognition = 0;  // NaN where the method failed
  double visibleIndexRelativeError = 0;  // mean over pictures of |M_img - M_vis| / M_vis
  double concentrationError = 0;         // of the pooled counts
  std::string failure;
};
// The effects and parameters of the robustness curves (the paper's camera: noise 0, no blur,
// shutter 0.005 ms, a lossless file).
std::vector<std::pair<std::string, std::vector<double>>> robustnessSweeps();
CameraEffects effectFor(const std::string& effect, double parameter);
RobustnessPoint robustnessPoint(const std::string& effect, double parameter,
                                std::span<const PhotoTile> tiles, const PhotoValidateOptions& options);

}  // namespace drumseg::imaging
