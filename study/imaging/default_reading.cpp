#include "study/imaging/default_reading.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>

#include "study/imaging/validation.h"

namespace drumseg::imaging {

SpotOptions GivenSpots::options() const {
  SpotOptions s;
  s.maxArea_px = maxArea;
  overrideIn(s);
  return s;
}

void GivenSpots::overrideIn(SpotOptions& spots) const {
  if (threshold) spots.threshold = *threshold;
  if (bigArea) spots.bigMinArea_px = *bigArea;
  if (smallArea) spots.smallMinArea_px = *smallArea;
}

SpotReading detectWith(const GrayImage& gray, const DrumCircle& drum, const SpotOptions& spots,
                       std::string origin) {
  SpotReading r{spots, std::move(origin), -1, -1, {}};
  r.detections = detectBrightSpots(gray, drum, spots);
  return r;
}

std::string windowName(int x0, int y0, int size) {
  return "the " + std::to_string(size) + "x" + std::to_string(size) + " window at (" +
         std::to_string(x0) + ", " + std::to_string(y0) + ")";
}

// The boundary from the picture's own bright areas inside the drum, so that a picture at a
// finer scale than the paper's 5.76 px/mm (an enlarged render, a closer camera) still reads both
// sizes. Where the areas do not
// form two sizes, or split at or below the paper's boundary (SpotOptions, 9 px), that boundary
// stays. Returns how the boundary was chosen.
namespace {

// The areas of the drum's bright spots at `spots.threshold` that peak in the upper half between
// the threshold and the brightest peak. Highlights are the brightest things in a bead photo (the
// paper's lamp saturates them); noise that just crosses the threshold on a bead's body would
// form a third, tiny size.
std::vector<int> brightestAreas(const GrayImage& gray, const DrumCircle& drum, const SpotOptions& spots) {
  SpotOptions all = spots;
  all.smallMinArea_px = 1;
  all.bigMinArea_px = 2;
  const std::vector<Detection> found = detectBrightSpots(gray, drum, all);
  int brightest = 0;
  for (const Detection& d : found) brightest = std::max(brightest, d.peakGray);
  std::vector<int> areas;
  for (const Detection& d : found) {
    if (2 * d.peakGray >= spots.threshold + brightest) areas.push_back(d.area_px);
  }
  return areas;
}

}  // namespace

std::string splitClassesOnTheWholeDrum(const GrayImage& gray, const DrumCircle& drum,
                                       SpotOptions& spots, bool setSmallMinArea) {
  const std::vector<int> areas = brightestAreas(gray, drum, spots);
  try {
    const AreaClasses c = splitAreaClasses(areas, "", "");
    // Never below the paper's boundary: at its 5.76 px/mm or finer a smaller highlight is a
    // small bead, and a split lower down is one of small beads' sizes (dim or noisy ones).
    if (c.bigMinArea_px <= spots.bigMinArea_px) {
      return "as in the paper: the picture's brightest areas split at " +
             std::to_string(c.bigMinArea_px) + " px, not above it";
    }
    spots.bigMinArea_px = c.bigMinArea_px;
    if (setSmallMinArea) spots.smallMinArea_px = c.smallMinArea_px;
    checkSpotOptions(spots);
    return "from the picture's " + std::to_string(c.areas) + " brightest areas";
  } catch (const std::exception&) {
    return "as in the paper: the bright areas do not form two sizes";
  }
}

namespace {

// The window is a sample of the bed: its classes are used where the whole drum has both, at
// least kMinAreasPerClass areas each (the fewest calibrateSpots splits into two sizes). A class
// the drum lacks means the window's two sizes were not the drum's: on an enlarged picture a
// 150 px window holds a few highlights, and the pieces its edge cuts off them form a "small" size.
constexpr int kMinAreasPerClass = 8;
std::string classTheDrumLacks(const SpotReading& r) {
  int big = 0, small = 0;
  for (const Detection& d : r.detections) (d.beadClass == BeadClass::Small ? small : big)++;
  if (big >= kMinAreasPerClass && small >= kMinAreasPerClass) return "";
  return "its big >= " + std::to_string(r.spots.bigMinArea_px) + " px at threshold " +
         std::to_string(r.spots.threshold) + " reads " + std::to_string(big) + " big and " +
         std::to_string(small) + " small areas on the whole drum, fewer than " +
         std::to_string(kMinAreasPerClass) + " of one class";
}

// The window's boundary must be the drum's where the drum's brightest areas say clearly where
// theirs is (two sizes of kMinAreasPerClass areas or more each): more than kApart times apart,
// the window's split fell between other things than the two bead sizes. A quality-98 JPEG of
// the ci study's photo_like_render.png calibrated big >= 18 px on its window (its compression
// specks as the small size) and read 311 big / 14 small, where the drum's highlights split at
// 154 px and the PNG reads 49 / 262. Calibrations that read right stay within 1.25 of the drum's
// split on the renders (OwnRender.*) and within 2.5 on POV-Ray's 1-6 px highlights (2 px against
// 5 px); where the drum's split is not clear (a handful of beads: 19 and 1) nothing is compared.
constexpr double kApart = 4.0;
std::string boundaryNotTheDrums(const GrayImage& gray, const DrumCircle& drum, const SpotOptions& spots) {
  AreaClasses c;
  try {
    c = splitAreaClasses(brightestAreas(gray, drum, spots), "", "");
  } catch (const std::exception&) {
    return "";  // no two sizes on the drum: nothing to compare with
  }
  const int big = c.areas - c.smallAreas;
  if (c.smallAreas < kMinAreasPerClass || big < kMinAreasPerClass) return "";
  const double window = spots.bigMinArea_px, drumSplit = c.bigMinArea_px;
  if (drumSplit <= kApart * window && window <= kApart * drumSplit) return "";
  return "its big >= " + std::to_string(spots.bigMinArea_px) + " px at threshold " + std::to_string(spots.threshold) +
         " is not the drum's boundary (its " + std::to_string(c.areas) + " brightest areas split at " +
         std::to_string(c.bigMinArea_px) + " px, " + std::to_string(c.smallAreas) + " small and " +
         std::to_string(big) + " big): the window could not decide the sizes";
}

// checkSpotOptions' message for options out of range (given ones against calibrated ones), or "".
std::string outOfRange(const SpotOptions& spots) {
  try {
    checkSpotOptions(spots);
    return "";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

}  // namespace

// The paper's step 4 done for the user: threshold and classes from the window of the bed with
// the most texture (calibrateOnBedWindow). Where no window calibrates, the given options
// contradict it or the drum lacks one of its classes: the fixed threshold and the whole drum's
// split, saying why.
SpotReading readWithBedCalibration(const GrayImage& gray, const DrumCircle& drum, const GivenSpots& given,
                                   int windowSize_px) {
  std::string refusal;
  std::optional<CalibrationWindow> w;
  try {
    w = calibrateOnBedWindow(gray, drum, windowSize_px, given.options(), WindowRank::Texture);
  } catch (const std::exception& e) {
    refusal = std::string("not calibrated: ") + e.what();
  }
  if (w) {
    SpotOptions spots = w->calibration.options;
    given.overrideIn(spots);
    const std::string window = windowName(w->x0, w->y0, windowSize_px);
    refusal = outOfRange(spots);
    if (refusal.empty()) {
      SpotReading r = detectWith(gray, drum, spots, "calibrated on " + window);
      r.windowX_px = w->x0;
      r.windowY_px = w->y0;
      refusal = classTheDrumLacks(r);
      if (refusal.empty()) refusal = boundaryNotTheDrums(gray, drum, spots);
      if (refusal.empty()) return r;
    }
    refusal = "the calibration on " + window + " was not used: " + refusal;
  }
  SpotOptions spots = given.options();
  const std::string split = splitClassesOnTheWholeDrum(gray, drum, spots, !given.smallArea);
  checkSpotOptions(spots);
  return detectWith(gray, drum, spots, split + "; " + refusal);
}

}  // namespace drumseg::imaging
