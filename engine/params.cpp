// Parameter validation and the collision periods of every pair type (paper section 2).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/contact_law.h"
#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Throws unless lo <(=) v <(=) hi; the message names the value and the allowed range.
void requireRange(const char* field, double v, double lo, bool loOpen, double hi, bool hiOpen) {
  const bool okLo = loOpen ? v > lo : v >= lo;
  const bool okHi = hiOpen ? v < hi : v <= hi;
  if (std::isfinite(v) && okLo && okHi) return;
  std::string range = std::string(loOpen ? "(" : "[") + num(lo) + ", " +
                      (std::isinf(hi) ? std::string("inf") : num(hi)) + (hiOpen ? ")" : "]");
  throw ParameterError(field, "value " + num(v) + " is outside the allowed range " + range);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

double sphereMass(double diameter_m, double density) {
  return density * std::numbers::pi / 6.0 * diameter_m * diameter_m * diameter_m;
}

}  // namespace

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
  requireRange("contact.collisionTime_s", contact.collisionTime_s, 0.0, false, kInf, true);
  if (contact.collisionTime_s > 0.0) {
    requireRange("contact.ktOverKn", contact.ktOverKn, 0.0, true, kInf, true);
  } else {
    requireRange("contact.kn_Npm", contact.kn_Npm, 0.0, true, kInf, true);
    requireRange("contact.kt_Npm", contact.kt_Npm, 0.0, true, kInf, true);
  }
  requireRange("integration.dt_s", integration.dt_s, 0.0, true, kInf, true);
  requireRange("integration.gravity_mps2", integration.gravity_mps2, 0.0, false, kInf, true);
  requireRange("integration.skin_m", integration.skin_m, 0.0, true, kInf, true);
  requireRange("integration.maxOverlapFraction", integration.maxOverlapFraction, 0.0, true, 1.0,
               false);
  requireRange("integration.threads", integration.threads, 0.0, false, 4096.0, false);

  // Time step rule (Ting & Corkum): dt <= a tenth of the smallest collision period.
  const CollisionPeriods p = collisionPeriodsOf(*this);
  const double limit = 0.1 * p.smallest_s();
  if (integration.dt_s > limit) {
    throw ParameterError(
        "integration.dt_s",
        "value " + num(integration.dt_s) + " s exceeds a tenth of the smallest collision period (" +
            num(p.smallest_s()) + " s; small-small normal " + num(p.smallSmallNormal_s) +
            " s, small-wall normal " + num(p.smallWallNormal_s) + " s, tangential " +
            num(p.smallSmallTangential_s) + " s): allowed range (0, " + num(limit) + "]");
  }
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
                   smallWallNormal_s, smallWallTangential_s});
}

// Periods for the lightest beads of each species (dMin), which are the shortest. Normal: the
// pair's effective mass m = mi mj / (mi + mj) (wall: mi) and kn; tangential: (2/7) m and kt
// (Table 1), so kt = (2/7) kn gives equal periods.
CollisionPeriods collisionPeriodsOf(const SimParams& p) {
  const double e = p.material.restitution;
  const double mb = sphereMass(p.big.dMin_m, p.material.density_kgpm3);
  const double ms = sphereMass(p.small.dMin_m, p.material.density_kgpm3);
  auto pair = [&](double m, double& tn, double& tt) {
    double kn = p.contact.kn_Npm, kt = p.contact.kt_Npm;
    if (p.contact.collisionTime_s > 0.0) {
      kn = contact::stiffnessForPeriod(m, p.contact.collisionTime_s, e);
      kt = p.contact.ktOverKn * kn;
    }
    tn = contact::collisionPeriod_s(m, kn, e);
    tt = contact::collisionPeriod_s(2.0 / 7.0 * m, kt, e);
  };
  CollisionPeriods c{};
  pair(mb * mb / (mb + mb), c.bigBigNormal_s, c.bigBigTangential_s);
  pair(ms * ms / (ms + ms), c.smallSmallNormal_s, c.smallSmallTangential_s);
  pair(mb * ms / (mb + ms), c.bigSmallNormal_s, c.bigSmallTangential_s);
  pair(mb, c.bigWallNormal_s, c.bigWallTangential_s);
  pair(ms, c.smallWallNormal_s, c.smallWallTangential_s);
  return c;
}

}  // namespace drumseg
