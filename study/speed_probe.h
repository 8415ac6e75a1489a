// The engine's speed for each run of a study, measured on a state like the run's own: the
// estimate behind `drumseg plan`'s cost and `drumseg submit`'s per-run times and --time.
//
// A lattice of touching small beads (the old probe) ran ~2-3x faster than a settled
// bi-disperse bed, and a bed at rest faster than one that turns, so each run is measured on
// its own beads in its own drum length: the drum of radius min(R, 20 mm) filled like the run's
// bed (settling capped at 0.3 s simulated), then turned at the run's Froude number, 2,000
// steps to set the bed moving and rebuild the neighbour lists, then 2,000 steps timed. Per
// particle-step the cost depends on the local packing, so the small drum stands for a larger
// one up to the bench's 41k beads (0.9e7-1.1e7 particle-steps/s there, docs/performance.md),
// but not for the paper drum's 160k: those runs went at 4.4e6-5.3e6 against a probe of 1.2e7 on
// this host (the state no longer fits the caches), so their estimate is up to 2.5x short.
// One fill per bed, one thread per probe.
//
// `concurrent` probes run at once, as make -jN runs N runs side by side: each is timed while the
// others step (a probe that finishes early keeps stepping until all are done), so the rate
// includes what runs sharing the machine cost each other (caches, memory bandwidth, cores that
// are hyperthreads of one), and the probe takes 1/N of the time. On this project's quiet 2-core
// host two at once cost nothing: studies/reduced.yaml's 63 probes gave a median of 1.26e7-1.28e7
// particle-steps/s two at once against 0.93e7-1.03e7 alone (2 alternating rounds).
#pragma once

#include <iosfwd>
#include <map>
#include <string>

#include "study/config.h"

namespace drumseg::study {

// particle-steps/s of each run on one thread with `concurrent` (>= 1) runs at once, by run id.
std::map<std::string, double> probeRunSpeeds(const StudySpec& study, std::ostream& log, int concurrent = 1);

}  // namespace drumseg::study
