// The threshold and bead classes a user gets without choosing them: `drumseg photo`'s default
// and the method as photo-validate runs it (photo_validate.h runMethodAsUser), one procedure for
// both. The paper's step 4 on one window of the bed (calibrateOnBedWindow, WindowRank::Texture),
// kept where its classes read at least 8 areas each on the whole drum; else the paper's fixed
// threshold (215) and the whole drum's split (splitClassesOnTheWholeDrum). Options the user gave
// win over calibrated ones.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "study/imaging/bright_spots.h"

namespace drumseg::imaging {

// Options given on the command line (unset: chosen by the reading).
struct GivenSpots {
  std::optional<int> threshold, bigArea, smallArea;
  int maxArea = 0;
  SpotOptions options() const;               // the defaults with the given ones set
  void overrideIn(SpotOptions& spots) const;  // the given ones over `spots`
};

// Threshold and area classes for one picture, where they came from (for the printed line; the
// calibration window's corner, -1 when none was used), and the detections they give.
struct SpotReading {
  SpotOptions spots;
  std::string origin;
  int windowX_px = -1, windowY_px = -1;
  std::vector<Detection> detections;
};

SpotReading detectWith(const GrayImage& gray, const DrumCircle& drum, const SpotOptions& spots,
                       std::string origin);

// "the S x S window at (x, y)"
std::string windowName(int x0, int y0, int size);

// The big/small boundary from the picture's own bright areas inside the drum at spots' threshold
// (splitAreaClasses), never below spots' boundary; sets spots and returns how it was chosen.
std::string splitClassesOnTheWholeDrum(const GrayImage& gray, const DrumCircle& drum,
                                       SpotOptions& spots, bool setSmallMinArea);

// The default reading (above) on a calibration window of windowSize_px.
SpotReading readWithBedCalibration(const GrayImage& gray, const DrumCircle& drum, const GivenSpots& given,
                                   int windowSize_px);

}  // namespace drumseg::imaging
