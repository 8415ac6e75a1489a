// The free surface and the dynamic angle of repose from a photo, by the simulation's own ruler
// (study/analysis/repose.h: columns along the surface, the highest bead of each that is not
// airborne, a line fitted over the central part of the chord; reposeParamsForFrontLayer, the
// frame's parameters with the airborne gap of a single visible layer): the detected
// beads, at their positions on the drum cross-section (detectionsToMetres) with the nominal
// diameters of their classes, are the beads it measures. A photo and a run frame are then
// compared on one definition, and a photo can calibrate a run's friction on the angle.
#pragma once

#include <span>

#include "study/analysis/repose.h"
#include "study/imaging/bright_spots.h"

namespace drumseg::imaging {

// mixing: the drum radius and the nominal diameters. angle_deg NaN when fewer than 3 columns
// hold a surface bead (no bed, or no detection).
analysis::ReposeResult photoFreeSurface(std::span<const Detection> detections,
                                        const DrumCircle& drum, const ImageMixingOptions& mixing);

}  // namespace drumseg::imaging
