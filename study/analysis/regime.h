// Froude number and transverse flow regime of a rotating drum.
//
// Fr = R omega^2 / g (paper, "Validation"; R the drum radius, omega in rad/s).
// Regimes after Mellmann (2001), "The transverse motion of solids in rotating cylinders - forms
// of motion and transition behavior", Powder Technol. 118, 251-270, Table 1: slumping
// 1e-5 < Fr < 1e-3, rolling 1e-4 < Fr < 1e-2, cascading 1e-3 < Fr < 1e-1, cataracting
// 0.1 < Fr < 1, centrifuging Fr >= 1. Mellmann's ranges overlap (the transitions also depend on
// fill level and wall friction). The default thresholds follow the paper's own classification
// of its drum (R = 0.1 m): 2 rpm slumping (Fr = 4.5e-4), 4 rpm rolling (1.8e-3), 8-32 rpm
// cascading (7.2e-3 .. 0.115), 56 and 80 rpm cataracting (0.35, 0.72). slumping/rolling at 1e-3
// and rolling/cascading at 4e-3 lie inside Mellmann's overlaps; cascading/cataracting is put at
// 0.2, above Mellmann's 0.1, because the paper calls 32 rpm (Fr = 0.115) cascading;
// cataracting/centrifuging at Fr = 1 (gravity balanced at the wall).
// Sliding and surging (Mellmann's lowest regimes, with a slipping
// wall) are not distinguished: the paper's roughened wall prevents sliding. Fr = 0 is Static.
#pragma once

#include <string>

namespace drumseg::analysis {

// Throws std::invalid_argument for R <= 0, rpm < 0 or g <= 0.
double froudeNumber(double drumRadius_m, double rpm, double gravity_mps2 = 9.81);

enum class FlowRegime { Static, Slumping, Rolling, Cascading, Cataracting, Centrifuging };

struct RegimeThresholds {  // Froude numbers at the transitions, increasing
  double slumpingToRolling = 1e-3;
  double rollingToCascading = 4e-3;
  double cascadingToCataracting = 0.2;
  double cataractingToCentrifuging = 1.0;
};

// Throws std::invalid_argument for a negative or NaN Froude number or thresholds not increasing.
FlowRegime flowRegime(double froude, const RegimeThresholds& thresholds = {});
std::string regimeName(FlowRegime regime);  // "static", "slumping", "rolling", ...

}  // namespace drumseg::analysis
