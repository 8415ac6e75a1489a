// Rolling-resistance sub-models (`contact.rolling.model`): a couple at each contact against
// the relative rolling of the two surfaces, limited to mu_r R* |F_n|.
//
// The rolling velocity of a contact (Wang et al., Particuology 23 (2015) 49, eq. 31; LAMMPS
// pair granular `rolling sds`): v_r = R* (w_i - w_j) x n, with n from j to i (a wall: from
// the wall into the particle, and w_j = Omega z, the turning drum). A rolling "force" F_r
// against it gives the couple on i, M = R* n x F_r, and -M on j.
//
//  - epsd2 (Iwashita & Oda, J. Eng. Mech. 124 (1998) 285; Wensrich & Katterfeld, Powder
//    Technol. 217 (2012) 409; LAMMPS `rolling sds` with k_roll = k_t, gamma_roll = 0): an
//    elastic-plastic spring. Its history h_r (m) is advanced by v_r dt in the tangent plane
//    (turned with the contact like the tangential spring), F_r = -k_t h_r, i.e. a couple
//    stiffness k_r = k_t R*^2 on the relative rotation, no dashpot, capped at
//    |F_r| <= mu_r |F_n| (|M| <= mu_r R* |F_n|) with h_r rescaled on the cap. h_r keeps its
//    sign when i and j swap (v_r does: both w_i - w_j and n flip).
//  - cdt (constant directional torque, "type A"): |M| = mu_r R* |F_n| against the relative
//    rolling, F_r = -mu_r |F_n| v_r / |v_r| (zero when v_r = 0). No history; it jitters at rest.
//
// What a sub-model provides is listed in with_rolling.h.
#pragma once

#include <array>
#include <cmath>

#include "engine/contact_law.h"

namespace drumseg {

namespace contact {

// v_r = R* (w x n) of a contact with couple kinematics.
struct RollingVelocity {
  double x, y, z;
};
inline RollingVelocity rollingVelocity(const ContactPoint& p) {
  return {p.rStar * (p.wy * p.nz - p.wz * p.ny), p.rStar * (p.wz * p.nx - p.wx * p.nz),
          p.rStar * (p.wx * p.ny - p.wy * p.nx)};
}

// M = R* n x F_r into f.
inline void rollingCouple(const ContactPoint& p, double frx, double fry, double frz, ContactForce& f) {
  f.mx = p.rStar * (p.ny * frz - p.nz * fry);
  f.my = p.rStar * (p.nz * frx - p.nx * frz);
  f.mz = p.rStar * (p.nx * fry - p.ny * frx);
}

}  // namespace contact

struct Epsd2Rolling {
  static constexpr const char* kName = "epsd2";
  using History = Spring;  // h_r (m)
  static constexpr int kHistoryWidth = 3;
  static constexpr std::array<double, 3> kHistorySwap = {1.0, 1.0, 1.0};
  static constexpr bool hasSpring = true;

  template <bool Branchless>
  static void couple(const ContactPoint& p, ContactForce& f, Spring& s) {
    const contact::RollingVelocity v = contact::rollingVelocity(p);
    double frx, fry, frz;
    contact::cappedSpring<Branchless>(s, p.nx, p.ny, p.nz, v.x, v.y, v.z, p.dt, f.kt, 0.0, p.muRoll * f.normal, frx,
                                      fry, frz);
    contact::rollingCouple(p, frx, fry, frz, f);
  }
  // 1/2 k_t |h_r|^2 (= 1/2 k_r theta^2).
  static double energy(double kt, const Spring& h) { return 0.5 * kt * (h.x * h.x + h.y * h.y + h.z * h.z); }
};

struct CdtRolling {
  static constexpr const char* kName = "cdt";
  using History = NoHistory;
  static constexpr int kHistoryWidth = 0;
  static constexpr std::array<double, 0> kHistorySwap = {};
  static constexpr bool hasSpring = false;

  template <bool>
  static void couple(const ContactPoint& p, ContactForce& f, NoHistory&) {
    const contact::RollingVelocity v = contact::rollingVelocity(p);
    const double v2 = v.x * v.x + v.y * v.y + v.z * v.z;
    const bool rolling = v2 > 0.0;
    const double scale = rolling ? -p.muRoll * f.normal / std::sqrt(rolling ? v2 : 1.0) : 0.0;
    contact::rollingCouple(p, scale * v.x, scale * v.y, scale * v.z, f);
  }
};

}  // namespace drumseg
