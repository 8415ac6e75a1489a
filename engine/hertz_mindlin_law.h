// Hertz-Mindlin contacts, `contact.model: hertz_mindlin`: Hertz's normal force, Mindlin's
// no-slip tangential stiffness with a Coulomb limit, damping from the restitution as LIGGGHTS
// (normal_model_hertz, tangential_model_history) and DEM-Engine do it.
//
// For identical materials (Young's modulus E, Poisson ratio nu), effective values of a pair
//   E* = E / (2 (1 - nu^2)),  G* = E / (4 (2 - nu)(1 + nu)),
//   R* = Ri Rj / (Ri + Rj),   m* = mi mj / (mi + mj).
// Normal (Hertz; Johnson, Contact Mechanics, 1985, section 4.2):
//   F_n = 4/3 E* sqrt(R*) delta^(3/2) = kn delta, kn = 4/3 E* sqrt(R* delta);
//   the contact stiffness S_n = dF_n/ddelta = 2 E* sqrt(R* delta).
// Tangential (Mindlin no-slip; Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525):
//   S_t = 8 G* sqrt(R* delta); the spring h is advanced by v_t dt (contact_law.h), F_t = -S_t h,
//   limited to mu F_n (Cundall-Strack, the spring rescaled).
// Damping (Tsuji, Tanaka & Ishida, Powder Technol. 71 (1992) 239, in the form of the LIGGGHTS
// documentation "gran model hertz"):
//   beta = ln e / sqrt(ln^2 e + pi^2),
//   F_n,damp = -2 sqrt(5/6) beta sqrt(S_n m*) v_n,  F_t,damp = -2 sqrt(5/6) beta sqrt(S_t m*) v_t.
// The damping grows as delta^(1/4), which makes the restitution independent of the impact
// speed; it is not exactly e (beta is the linear oscillator's): the restitution the law gives
// is a function of e alone, a little below it (tests/engine/hertz_mindlin_test.cpp).
// No attraction: F_n is clipped at zero, as in the linear law.
// Walls: the same material as the beads (the paper gives no moduli for steel and acrylic
// plates, and a stiffer wall changes E* by at most a factor 2), flat (R* = R_particle, the
// cylinder's curvature neglected: R/r >= 50 here) and infinitely heavy (m* = m_particle).
//
// Time step: a tenth of the smaller of the Rayleigh time of the smallest bead,
//   T_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),  G = E / (2 (1 + nu))
// (Li, Xu & Thornton, Powder Technol. 160 (2005) 219), and the Hertz contact duration
//   t_H = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
// (Johnson 1985, eq. 11.24, the constant 2.87; 2.868 = 2 (15/16)^(2/5) * integral of
// (1 - x^(5/2))^(-1/2) over [0, 1]) of every pair type at the characteristic impact speed
// v = Omega R + sqrt(2 g D), the drum wall's speed plus a free fall across the drum's diameter.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/contact_law.h"
#include "engine/parameter_checks.h"

namespace drumseg {

namespace contact {

inline constexpr double kHertzDurationConstant = 2.868;

// Undamped Hertz contact duration (s) at relative approach speed v.
inline double hertzDuration_s(double mEff_kg, double rEff_m, double eStar_Pa, double speed_mps) {
  return kHertzDurationConstant * std::pow(mEff_kg * mEff_kg / (rEff_m * eStar_Pa * eStar_Pa * speed_mps), 0.2);
}

// Rayleigh time (s) of a sphere of radius r.
inline double rayleighTime_s(double radius_m, double density_kgpm3, double youngs_Pa, double poisson) {
  const double shear = youngs_Pa / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius_m * std::sqrt(density_kgpm3 / shear) / (0.1631 * poisson + 0.8766);
}

// E* and G* of two bodies of the same material.
inline double hertzEffectiveModulus(double youngs_Pa, double poisson) { return youngs_Pa / (2.0 * (1.0 - poisson * poisson)); }
inline double mindlinEffectiveShearModulus(double youngs_Pa, double poisson) {
  return youngs_Pa / (4.0 * (2.0 - poisson) * (1.0 + poisson));
}

// The damping sub-model of Hertz-Mindlin (Tsuji et al. 1992 as LIGGGHTS writes it):
// eta = factor sqrt(S m*) for a contact stiffness S (normal S_n, tangential S_t),
// factor = -2 sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2).
struct TsujiHertzDamping {
  struct Coefficients {
    double factor = 0;  // >= 0
  };
  static Coefficients coefficients(double restitution) {
    const double l = std::log(restitution);
    const double beta = l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
    return {-2.0 * std::sqrt(5.0 / 6.0) * beta};
  }
  static double eta(const Coefficients& c, double stiffness, double mEff) { return c.factor * std::sqrt(stiffness * mEff); }
};

}  // namespace contact

struct HertzMindlinLaw {
  static constexpr const char* kName = "hertz_mindlin";
  // Normal: SpringDashpotNormal with Hertz's kn; damping: TsujiHertzDamping; tangential: the
  // Coulomb spring with Mindlin's S_t (its history); no couple.
  using Tangential = contact::CoulombTangential;
  using History = Tangential::History;
  static constexpr int kHistoryWidth = Tangential::kHistoryWidth;
  static constexpr std::array<double, 3> kHistorySwap = Tangential::kHistorySwap;
  static constexpr bool kCouple = false;
  static constexpr double kTimeStepShare = 0.1;  // of the smaller of T_R and t_H

  using Damping = contact::TsujiHertzDamping;
  struct Coefficients {
    double eStar = 0, gStar = 0;  // Pa
    Damping::Coefficients damping;
  };

  static Coefficients coefficients(const SimParams& p) {
    return {contact::hertzEffectiveModulus(p.contact.youngsModulus_Pa, p.contact.poissonRatio),
            contact::mindlinEffectiveShearModulus(p.contact.youngsModulus_Pa, p.contact.poissonRatio),
            Damping::coefficients(p.material.restitution)};
  }
  static void validate(const SimParams& p);
  static CollisionPeriods periods(const SimParams& p);
  static std::vector<double> fingerprint(const SimParams& p) {
    return {p.contact.youngsModulus_Pa, p.contact.poissonRatio};
  }
  // The characteristic impact speed of the time-step rule (m/s).
  static double impactSpeed_mps(const SimParams& p);

  static double pairTerm(const Coefficients&, double mi, double mj) { return mi * mj / (mi + mj); }

  template <bool Branchless>
  static void force(const Coefficients& c, double mEff, double rEff, const ContactPoint& p, Spring& h,
                    ContactForce& f) {
    const double root = std::sqrt(rEff * p.delta);
    const double kn = 4.0 / 3.0 * c.eStar * root;
    const double sn = 2.0 * c.eStar * root, st = 8.0 * c.gStar * root;
    const double etaN = Damping::eta(c.damping, sn, mEff), etaT = Damping::eta(c.damping, st, mEff);
    contact::springDashpotSlider<Branchless>(kn, st, etaN, etaT, p, h, f);
  }
  static void pair(const Coefficients& c, double mEff, double ri, double rj, const ContactPoint& p, Spring& s,
                   ContactForce& f) {
    force<true>(c, mEff, ri * rj / (ri + rj), p, s, f);
  }
  static void wall(const Coefficients& c, double m, double r, const ContactPoint& p, Spring& s, ContactForce& f) {
    force<false>(c, m, r, p, s, f);
  }

  // 8/15 E* sqrt(R*) delta^(5/2) (the work of F_n) + 1/2 S_t |h|^2.
  static double pairEnergy(const Coefficients& c, double, double, double ri, double rj, double delta,
                           const Spring& h) {
    return energy(c, ri * rj / (ri + rj), delta, h);
  }
  static double wallEnergy(const Coefficients& c, double, double r, double delta, const Spring& h) {
    return energy(c, r, delta, h);
  }

  // The tangential stiffness S_t of a contact (a rolling spring's, with_rolling.h), and the
  // largest of a pair type: at the deepest overlap of an undamped Hertz impact at the
  // characteristic speed v, delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, 11.4).
  static double pairTangentialStiffness(const Coefficients& c, double, double, double ri, double rj, double delta) {
    return 8.0 * c.gStar * std::sqrt(ri * rj / (ri + rj) * delta);
  }
  static double wallTangentialStiffness(const Coefficients& c, double, double r, double delta) {
    return 8.0 * c.gStar * std::sqrt(r * delta);
  }
  static double tangentialStiffness(const SimParams& p, const PairType& t) {
    const Coefficients c = coefficients(p);
    const double v = impactSpeed_mps(p);
    const double delta = std::pow(15.0 * t.mEff_kg * v * v / (16.0 * c.eStar * std::sqrt(t.rEff_m)), 0.4);
    return 8.0 * c.gStar * std::sqrt(t.rEff_m * delta);
  }

 private:
  static double energy(const Coefficients& c, double rEff, double delta, const Spring& h) {
    const double root = std::sqrt(rEff * delta);
    return 8.0 / 15.0 * c.eStar * root * delta * delta +
           0.5 * 8.0 * c.gStar * root * (h.x * h.x + h.y * h.y + h.z * h.z);
  }
};

}  // namespace drumseg
