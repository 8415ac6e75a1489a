// The impinging area of a cataracting drum (paper, Fig. 15 and its text): where the curtain of
// beads thrown off the shoulder lands on the bed, "intense collisions occur", the granular
// temperature is "significantly higher than other areas" and the particle concentration low.
// The paper finds it at 80 rpm and not at 56 rpm, and reads reverse segregation from it.
//
// Measured on the steady-state grid of fields.h: a cell is impinging when
//   hot         its granular temperature exceeds the active layer's mean temperature on the
//               centre normal line (fields.h VelocityProfile, the paper's Fig. 12 quantity): the
//               collisions are more intense than anywhere the dense layer flows; and
//   randomised  3 T > |<v>|^2: the fluctuation energy exceeds the mean flow's, so the beads
//               there move as a collision zone, not as a stream (a flowing layer, a flying
//               curtain and the rotating bed all carry more mean than fluctuating energy).
// Both bounds are a ratio of 1 between two energies of the same cell, not a fitted number.
// The area is reported as a share of the occupied cells' area (the bed's cross-section), with the
// impinging cells' mean bead density relative to the median occupied cell (< 1: dilute) and the
// hottest cell's temperature over the reference.
#pragma once

#include "study/analysis/fields.h"

namespace drumseg::analysis {

struct ImpingingArea {
  double areaFraction = 0;     // impinging cells / occupied cells; NaN without a reference
  int cells = 0;               // impinging cells
  int occupiedCells = 0;       // cells with a temperature (enough samples), centre in the drum
  double relativeDensity = 0;  // their mean samples per cell over the median occupied cell; NaN: none
  double hottestContrast = 0;  // max T over the occupied cells / the reference; NaN without one
};

// field: the steady-state grid; referenceTemperature_m2ps2: the active layer's mean temperature
// (NaN or <= 0 gives NaN measures); drumRadius_m > 0 (throws std::invalid_argument otherwise).
ImpingingArea impingingArea(const VelocityField& field, double referenceTemperature_m2ps2, double drumRadius_m);

}  // namespace drumseg::analysis
