#include "study/analysis/regime.h"

#include "study/analysis/check.h"

namespace drumseg::analysis {

double froudeNumber(double drumRadius_m, double rpm, double gravity_mps2) {
  detail::requirePositive("froudeNumber", "drumRadius_m", drumRadius_m);
  detail::requireNonNegative("froudeNumber", "rpm", rpm);
  detail::requirePositive("froudeNumber", "gravity_mps2", gravity_mps2);
  const double omega = rpm * 2.0 * 3.14159265358979323846 / 60.0;  // rad/s
  return drumRadius_m * omega * omega / gravity_mps2;
}

}  // namespace drumseg::analysis
