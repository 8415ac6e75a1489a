#include "study/analysis/regime.h"

#include <stdexcept>

#include "study/analysis/check.h"

namespace drumseg::analysis {

double froudeNumber(double drumRadius_m, double rpm, double gravity_mps2) {
  detail::requirePositive("froudeNumber", "drumRadius_m", drumRadius_m);
  detail::requireNonNegative("froudeNumber", "rpm", rpm);
  detail::requirePositive("froudeNumber", "gravity_mps2", gravity_mps2);
  const double omega = rpm * 2.0 * 3.14159265358979323846 / 60.0;  // rad/s
  return drumRadius_m * omega * omega / gravity_mps2;
}

FlowRegime flowRegime(double froude, const RegimeThresholds& t) {
  detail::requireNonNegative("flowRegime", "froude", froude);
  if (!(0 < t.slumpingToRolling && t.slumpingToRolling < t.rollingToCascading &&
        t.rollingToCascading < t.cascadingToCataracting &&
        t.cascadingToCataracting < t.cataractingToCentrifuging)) {
    throw std::invalid_argument(
        "flowRegime: RegimeThresholds must be positive and increasing (slumpingToRolling = " +
        detail::num(t.slumpingToRolling) + ", rollingToCascading = " +
        detail::num(t.rollingToCascading) + ", cascadingToCataracting = " +
        detail::num(t.cascadingToCataracting) + ", cataractingToCentrifuging = " +
        detail::num(t.cataractingToCentrifuging) + ")");
  }
  if (froude == 0) return FlowRegime::Static;
  if (froude < t.slumpingToRolling) return FlowRegime::Slumping;
  if (froude < t.rollingToCascading) return FlowRegime::Rolling;
  if (froude < t.cascadingToCataracting) return FlowRegime::Cascading;
  if (froude < t.cataractingToCentrifuging) return FlowRegime::Cataracting;
  return FlowRegime::Centrifuging;
}

std::string regimeName(FlowRegime regime) {
  switch (regime) {
    case FlowRegime::Static: return "static";
    case FlowRegime::Slumping: return "slumping";
    case FlowRegime::Rolling: return "rolling";
    case FlowRegime::Cascading: return "cascading";
    case FlowRegime::Cataracting: return "cataracting";
    case FlowRegime::Centrifuging: return "centrifuging";
  }
  return "unknown";
}

}  // namespace drumseg::analysis
