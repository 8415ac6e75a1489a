// The paper's contact law (eqs. 3-7, Table 1), `contact.model: linear`: a linear spring-dashpot
// normal force without attraction, a tangential spring-dashpot with a Coulomb slider, damping
// from the restitution, eta = 2 sqrt(m k) ln(1/e) / sqrt(pi^2 + ln^2(1/e)) with the normal
// effective mass m = mi mj / (mi + mj) (wall: mi) and (2/7) of it for the tangential part.
// Stiffness fixed (kn, kt in N/m for every pair) or per pair from a collision time
// (contact.collisionTime_s > 0: kn = m (pi^2 + ln^2(1/e)) / t_c^2, kt = ktOverKn kn): two
// instantiations, so that neither kernel tests the mode per contact.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/contact_law.h"
#include "engine/parameter_checks.h"

namespace drumseg {

namespace contact {

// Duration of a contact of the damped linear oscillator (mass m, spring k, damping from e):
// t = pi / (sqrt(k/m) sqrt(1 - zeta^2)) = sqrt(m/k) sqrt(pi^2 + ln^2(1/e)).
inline double collisionPeriod_s(double mass_kg, double stiffness_Npm, double restitution) {
  const double l = std::log(1.0 / restitution);
  return std::sqrt(mass_kg / stiffness_Npm) * std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// Inverse of collisionPeriod_s: the stiffness that gives period t for mass m.
inline double stiffnessForPeriod(double mass_kg, double period_s, double restitution) {
  const double l = std::log(1.0 / restitution);
  return mass_kg * (std::numbers::pi * std::numbers::pi + l * l) / (period_s * period_s);
}

// The damping sub-model of the linear law, from the restitution (paper Table 1):
// eta = 2 zeta sqrt(m k), zeta = ln(1/e) / sqrt(pi^2 + ln^2(1/e)), with m = m* and kn for the
// normal part, (2/7) m* and kt for the tangential one. Held as eta = coefficient * term: with a
// fixed stiffness term = sqrt(m*) and the coefficients 2 zeta sqrt(k); with a per-pair
// stiffness k = (k per unit mass) m*, term = m* and the coefficients 2 zeta sqrt(k per unit mass).
struct RestitutionDamping {
  struct Coefficients {
    double normal = 0, tangential = 0;
  };
  // kn, kt in N/m (fixed) or N/m per kg (per pair).
  static Coefficients coefficients(double restitution, double kn, double kt) {
    const double zeta = dampingRatio(restitution);
    return {2.0 * zeta * std::sqrt(kn), 2.0 * zeta * std::sqrt(kt * 2.0 / 7.0)};
  }
  static double normal(const Coefficients& c, double term) { return c.normal * term; }
  static double tangential(const Coefficients& c, double term) { return c.tangential * term; }
};

}  // namespace contact

// What both stiffness modes share: the name, the checks, the periods, the fingerprint.
struct LinearLawParams {
  static constexpr const char* kName = "linear";
  // Normal: SpringDashpotNormal with kn; damping: RestitutionDamping; tangential: the Coulomb
  // spring (its history); no couple (no rolling resistance, paper eq. 7).
  using Tangential = contact::CoulombTangential;
  using History = Tangential::History;
  static constexpr int kHistoryWidth = Tangential::kHistoryWidth;
  static constexpr std::array<double, 3> kHistorySwap = Tangential::kHistorySwap;
  static constexpr bool kCouple = false;
  // The time step may not exceed this share of the smallest collision period (the paper's
  // rule, after Ting & Corkum).
  static constexpr double kTimeStepShare = 0.1;
  static void validate(const SimParams& p);
  static CollisionPeriods periods(const SimParams& p);
  static std::vector<double> fingerprint(const SimParams& p) {
    return {p.contact.kn_Npm, p.contact.kt_Npm, p.contact.collisionTime_s, p.contact.ktOverKn};
  }
};

template <bool PerPairStiffness>
struct LinearLaw : LinearLawParams {
  using Damping = contact::RestitutionDamping;
  struct Coefficients {
    double kn = 0, kt = 0;     // fixed stiffness (N/m)
    double ktOverKn = 0;       // per pair
    double knPerMass = 0;      // per pair: kn = knPerMass m
    Damping::Coefficients damping;  // of the stiffness mode (term sqrt(m) or m)
  };

  static Coefficients coefficients(const SimParams& p) {
    const double e = p.material.restitution;
    Coefficients c;
    c.kn = p.contact.kn_Npm;
    c.kt = p.contact.kt_Npm;
    c.ktOverKn = p.contact.ktOverKn;
    if constexpr (PerPairStiffness) {
      c.knPerMass = contact::stiffnessForPeriod(1.0, p.contact.collisionTime_s, e);
      c.damping = Damping::coefficients(e, c.knPerMass, p.contact.ktOverKn * c.knPerMass);
    } else {
      c.damping = Damping::coefficients(e, p.contact.kn_Npm, p.contact.kt_Npm);
    }
    return c;
  }

  // Per list entry: sqrt(mEff) (fixed stiffness: it scales the damping) or mEff (per pair:
  // it scales stiffness and damping). Read, not computed per contact: a division and a root
  // per contact and step measured 1.5-4 % slower.
  static double pairTerm(const Coefficients&, double mi, double mj) {
    const double mEff = mi * mj / (mi + mj);
    if constexpr (PerPairStiffness) return mEff;
    else return std::sqrt(mEff);
  }

  // term: pairTerm for a pair, the same of the particle mass m for a wall (m* = m).
  template <bool Branchless>
  static void springDashpot(const Coefficients& c, double term, const ContactPoint& p, Spring& h, ContactForce& f) {
    double kn, kt;
    if constexpr (PerPairStiffness) {
      kn = c.knPerMass * term;
      kt = c.ktOverKn * kn;
    } else {
      kn = c.kn;
      kt = c.kt;
    }
    const double etaN = Damping::normal(c.damping, term);      // Table 1, m = mi mj / (mi + mj)
    const double etaT = Damping::tangential(c.damping, term);  // Table 1, m = (2/7) mi mj / (mi + mj)
    contact::springDashpotSlider<Branchless>(kn, kt, etaN, etaT, p, h, f);
  }
  static void pair(const Coefficients& c, double term, double, double, const ContactPoint& p, Spring& s,
                   ContactForce& f) {
    springDashpot<true>(c, term, p, s, f);
  }
  static void wall(const Coefficients& c, double m, double, const ContactPoint& p, Spring& s, ContactForce& f) {
    springDashpot<false>(c, wallTerm(m), p, s, f);
  }

  // 1/2 kn delta^2 + 1/2 kt |h|^2.
  static double pairEnergy(const Coefficients& c, double mi, double mj, double, double, double delta,
                           const Spring& h) {
    return energy(c, mi * mj / (mi + mj), delta, h);
  }
  static double wallEnergy(const Coefficients& c, double m, double, double delta, const Spring& h) {
    return energy(c, m, delta, h);
  }

  // The tangential stiffness kt of a contact (a rolling spring's, with_rolling.h), and the
  // largest of a pair type (the time-step rule).
  static double pairTangentialStiffness(const Coefficients& c, double mi, double mj, double, double, double) {
    if constexpr (PerPairStiffness) return c.ktOverKn * c.knPerMass * (mi * mj / (mi + mj));
    else return c.kt;
  }
  static double wallTangentialStiffness(const Coefficients& c, double m, double, double) {
    if constexpr (PerPairStiffness) return c.ktOverKn * c.knPerMass * m;
    else return c.kt;
  }
  static double tangentialStiffness(const SimParams& p, const PairType& t) {
    if (p.contact.collisionTime_s > 0.0)
      return p.contact.ktOverKn * contact::stiffnessForPeriod(t.mEff_kg, p.contact.collisionTime_s, p.material.restitution);
    return p.contact.kt_Npm;
  }

 private:
  static double wallTerm(double m) {
    if constexpr (PerPairStiffness) return m;
    else return std::sqrt(m);
  }
  static double energy(const Coefficients& c, double mEff, double delta, const Spring& h) {
    double kn = c.kn, kt = c.kt;
    if constexpr (PerPairStiffness) {
      kn = c.knPerMass * mEff;
      kt = c.ktOverKn * kn;
    }
    return 0.5 * kn * delta * delta + 0.5 * kt * (h.x * h.x + h.y * h.y + h.z * h.z);
  }
};

using LinearFixedLaw = LinearLaw<false>;
using LinearPerPairLaw = LinearLaw<true>;

}  // namespace drumseg
