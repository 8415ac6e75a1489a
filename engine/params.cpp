// Parameter validation; the contact law checks its own keys and its time-step rule.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/contact_model.h"
#include "engine/parameter_checks.h"
#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg {

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void requireRange(const char* field, double v, double lo, bool loOpen, double hi, bool hiOpen) {
  const bool okLo = loOpen ? v > lo : v >= lo;
  const bool okHi = hiOpen ? v < hi : v <= hi;
  if (std::isfinite(v) && okLo && okHi) return;
  std::string range = std::string(loOpen ? "(" : "[") + formatNumber(lo) + ", " +
                      (std::isinf(hi) ? std::string("inf") : formatNumber(hi)) + (hiOpen ? ")" : "]");
  throw ParameterError(field, "value " + formatNumber(v) + " is outside the allowed range " + range);
}

void SimParams::validate() const {
  requireRange("drum.radius_m", drum.radius_m, 0.0, true, kInf, true);
  requireRange("drum.length_m", drum.length_m, 0.0, true, kInf, true);
  requireRange("drum.rpm", drum.rpm, 0.0, false, kInf, true);
  for (const auto& [name, sp] : {std::pair{"big", big}, std::pair{"small", small}}) {
    const std::string f = name;
    requireRange((f + ".dMin_m").c_str(), sp.dMin_m, 0.0, true, kInf, true);
    requireRange((f + ".dMax_m").c_str(), sp.dMax_m, sp.dMin_m, false, kInf, true);
    // A bead must fit between the faceplates and inside the cylinder.
    const double fit = std::min(drum.length_m, 2.0 * drum.radius_m);
    requireRange((f + ".dMax_m").c_str(), sp.dMax_m, 0.0, true, fit, true);
  }
  requireRange("material.density_kgpm3", material.density_kgpm3, 0.0, true, kInf, true);
  requireRange("material.restitution", material.restitution, 0.0, true, 1.0, false);
  requireRange("material.muParticle", material.muParticle, 0.0, false, kInf, true);
  requireRange("material.muCylinder", material.muCylinder, 0.0, false, kInf, true);
  requireRange("material.muFaceplate", material.muFaceplate, 0.0, false, kInf, true);
  requireRange("integration.dt_s", integration.dt_s, 0.0, true, kInf, true);
  requireRange("integration.gravity_mps2", integration.gravity_mps2, 0.0, false, kInf, true);
  requireRange("integration.skin_m", integration.skin_m, 0.0, true, kInf, true);
  requireRange("integration.maxOverlapFraction", integration.maxOverlapFraction, 0.0, true, 1.0,
               false);
  requireRange("integration.threads", integration.threads, 0.0, false, 4096.0, false);

  // The contact law's own keys and its time-step rule (with its rolling model's).
  contactLawEntry(*this).validate(*this);
}

void FillParams::validate() const {
  requireRange("fill.fillFraction", fillFraction, 0.0, true, 1.0, true);
  requireRange("fill.volumeRatio", volumeRatio, 0.0, true, kInf, true);
  requireRange("fill.packingFraction", packingFraction, 0.0, true, 0.74, false);
  requireRange("fill.settleKineticEnergy_J", settleKineticEnergy_J, 0.0, true, kInf, true);
  requireRange("fill.maxSettleTime_s", maxSettleTime_s, 0.0, true, kInf, true);
}

double CollisionPeriods::smallest_s() const {
  return std::min({bigBigNormal_s, bigBigTangential_s, smallSmallNormal_s, smallSmallTangential_s,
                   bigSmallNormal_s, bigSmallTangential_s, bigWallNormal_s, bigWallTangential_s,
                   smallWallNormal_s, smallWallTangential_s, rollingSpring_s});
}

CollisionPeriods collisionPeriodsOf(const SimParams& p) { return contactLawEntry(p).periods(p); }

}  // namespace drumseg
