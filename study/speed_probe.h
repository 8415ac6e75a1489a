// The engine's speed for each run of a study, measured on a state like the run's own: the
// estimate behind `drumseg plan`'s cost and `drumseg submit`'s per-run times and --time.
//
// A lattice of touching small beads (the old probe) ran ~2-3x faster than a settled
// bi-disperse bed, and a bed at rest faster than one that turns, so each run is measured on
// its own beads in its own drum length: the drum of radius min(R, 20 mm) filled like the run's
// bed (settling capped at 0.3 s simulated), then turned at the run's Froude number, 2,000
// steps to set the bed moving and rebuild the neighbour lists, then 2,000 steps timed. Per
// particle-step the cost depends on the local packing, not the drum's size, so the small drum
// stands for a large one. One fill per bed, one thread.
#pragma once

#include <iosfwd>
#include <map>
#include <string>

#include "study/config.h"

namespace drumseg::study {

// particle-steps/s on one thread, by run id.
std::map<std::string, double> probeRunSpeeds(const StudySpec& study, std::ostream& log);

}  // namespace drumseg::study
