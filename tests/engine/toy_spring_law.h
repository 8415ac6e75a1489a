// A toy contact law for the tests that show how a law and a rolling model are added: a pure
// linear spring F_n = k delta (k = contact.kn_Npm), no damping, no friction, no history.
// toy_contact_law_test.cpp registers it; toy_rolling_test.cpp adds a rolling model to it.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/contact_law.h"
#include "engine/parameter_checks.h"

namespace drumseg::testing {

// F_n = k delta with k = contact.kn_Npm; no tangential force.
struct ToySpringLaw {
  static constexpr const char* kName = "toy_spring";
  using History = NoHistory;
  static constexpr int kHistoryWidth = 0;
  static constexpr std::array<double, 0> kHistorySwap = {};
  static constexpr bool kCouple = false;
  struct Coefficients {
    double k;
  };
  static Coefficients coefficients(const SimParams& p) { return {p.contact.kn_Npm}; }
  static CollisionPeriods periods(const SimParams& p) {
    return periodsByPairType(p, [&](const PairType& t, double& tn, double& tt) {
      tn = tt = std::numbers::pi * std::sqrt(t.mEff_kg / p.contact.kn_Npm);
    });
  }
  static void validate(const SimParams& p) {
    if (p.integration.dt_s > 0.1 * periods(p).smallest_s())
      throw ParameterError("integration.dt_s", "above a tenth of the toy spring's half period");
  }
  static std::vector<double> fingerprint(const SimParams& p) { return {p.contact.kn_Npm}; }
  static double pairTerm(const Coefficients&, double, double) { return 0.0; }
  static void spring(const Coefficients& c, const ContactPoint& p, ContactForce& f) {
    f.normal = c.k * p.delta;
    f.tx = f.ty = f.tz = 0.0;
  }
  static void pair(const Coefficients& c, double, double, double, const ContactPoint& p, NoHistory&, ContactForce& f) {
    spring(c, p, f);
  }
  static void wall(const Coefficients& c, double, double, const ContactPoint& p, NoHistory&, ContactForce& f) {
    spring(c, p, f);
  }
  static double pairEnergy(const Coefficients& c, double, double, double, double, double delta, const NoHistory&) {
    return 0.5 * c.k * delta * delta;
  }
  static double wallEnergy(const Coefficients& c, double, double, double delta, const NoHistory&) {
    return 0.5 * c.k * delta * delta;
  }
};

}  // namespace drumseg::testing
