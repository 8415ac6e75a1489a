// A contact law composed of a base law (normal, damping and tangential: linear_law.h,
// hertz_mindlin_law.h) and a rolling-resistance sub-model (rolling_resistance.h), resolved at
// compile time: WithRolling<Base, Rolling> is itself a ContactLaw, registered as
// "base+rolling" and chosen by contact.model with contact.rolling.model. Its history is the
// base's followed by the rolling model's, each value with its own swap sign; it returns the
// rolling couple, so the kernels add it (ContactLaw::kCouple). A base law without rolling
// (contact.rolling.model: none) is used as it is: no rolling code is generated for it.
//
// What a base needs besides ContactLaw, for a rolling model with a spring (hasSpring):
// pairTangentialStiffness(c, mi, mj, ri, rj, delta) and wallTangentialStiffness(c, m, r, delta),
// the k_t of a contact (the spring's energy; the kernels take it from ContactForce::kt), and
// tangentialStiffness(params, pairType), the largest k_t of a pair type (the time-step rule).
//
// A rolling sub-model: kName, History (with a HistoryLayout, contact_law.h), kHistoryWidth,
// kHistorySwap, hasSpring, couple<Branchless>(p, f, h) (reads f.normal and f.kt, writes the
// couple f.mx, f.my, f.mz and its history h) and, with a spring, energy(kt, h). Adding one: a
// type (rolling_resistance.h has two) and one line, DRUMSEG_REGISTER_ROLLING(Base, Rolling), per
// base law it goes with (tests/engine/toy_rolling_test.cpp does exactly that); the built-in
// pairs are listed in rolling_laws.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "engine/contact_law.h"
#include "engine/parameter_checks.h"
#include "engine/rolling_resistance.h"

namespace drumseg {

namespace contact {

template <std::size_t A, std::size_t B>
constexpr std::array<double, A + B> joined(const std::array<double, A>& a, const std::array<double, B>& b) {
  std::array<double, A + B> out{};
  for (std::size_t k = 0; k < A; ++k) out[k] = a[k];
  for (std::size_t k = 0; k < B; ++k) out[A + k] = b[k];
  return out;
}

// The shortest half-period pi sqrt(I* / (k_t R*^2)) of a rolling spring over the pair types of
// the lightest beads (I* = Ii Ij / (Ii + Ij), a wall: Ii; I = 2/5 m r^2), k_t from ktOf(type).
template <class KtOf>
double rollingSpringPeriod(const SimParams& p, KtOf ktOf) {
  const double rb = 0.5 * p.big.dMin_m, rs = 0.5 * p.small.dMin_m;
  auto mass = [&](double r) { return p.material.density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * r * r * r; };
  auto period = [&](double mi, double ri, double mj, double rj, bool wall) {
    const double ii = 0.4 * mi * ri * ri, ij = wall ? 0.0 : 0.4 * mj * rj * rj;
    const double iEff = wall ? ii : ii * ij / (ii + ij);
    const PairType t = wall ? PairType{mi, ri, ri} : PairType{mi * mj / (mi + mj), ri * rj / (ri + rj), std::min(ri, rj)};
    return std::numbers::pi * std::sqrt(iEff / (ktOf(t) * t.rEff_m * t.rEff_m));
  };
  const double mb = mass(rb), ms = mass(rs);
  return std::min({period(mb, rb, mb, rb, false), period(ms, rs, ms, rs, false), period(mb, rb, ms, rs, false),
                   period(mb, rb, 0, 0, true), period(ms, rs, 0, 0, true)});
}

}  // namespace contact

// The composed history: the base's, then the rolling model's (value Base::kHistoryWidth on).
template <class BaseHistory, class RollingHistory, int BaseWidth>
struct ComposedHistory {
  BaseHistory base;
  RollingHistory rolling;
};
template <class B, class R, int W>
struct HistoryLayout<ComposedHistory<B, R, W>> {
  static ComposedHistory<B, R, W> load(const double* v, std::size_t at, std::size_t stride) {
    return {HistoryLayout<B>::load(v, at, stride), HistoryLayout<R>::load(v, at + W * stride, stride)};
  }
  static void store(const ComposedHistory<B, R, W>& h, double* v, std::size_t at, std::size_t stride) {
    HistoryLayout<B>::store(h.base, v, at, stride);
    HistoryLayout<R>::store(h.rolling, v, at + W * stride, stride);
  }
};

template <ContactLaw Base, class Rolling>
struct WithRolling {
  // "base+rolling", made at compile time: a law may be registered during static initialisation.
  static constexpr std::string_view kBaseName = Base::kName, kRollingName = Rolling::kName;
  static constexpr std::array<char, kBaseName.size() + kRollingName.size() + 2> kNameChars = [] {
    std::array<char, kBaseName.size() + kRollingName.size() + 2> a{};
    std::size_t at = 0;
    for (char c : kBaseName) a[at++] = c;
    a[at++] = '+';
    for (char c : kRollingName) a[at++] = c;
    return a;  // ends with '\0'
  }();
  static constexpr const char* kName = kNameChars.data();
  static constexpr int kBaseWidth = Base::kHistoryWidth;
  static constexpr int kHistoryWidth = Base::kHistoryWidth + Rolling::kHistoryWidth;
  static constexpr std::array<double, kHistoryWidth> kHistorySwap =
      contact::joined(Base::kHistorySwap, Rolling::kHistorySwap);
  static constexpr bool kCouple = true;
  using History = ComposedHistory<typename Base::History, typename Rolling::History, kBaseWidth>;
  using Coefficients = typename Base::Coefficients;

  static Coefficients coefficients(const SimParams& p) { return Base::coefficients(p); }
  static double pairTerm(const Coefficients& c, double mi, double mj) { return Base::pairTerm(c, mi, mj); }

  // The base's checks, the rolling coefficients, and the rolling spring's period in the
  // time-step rule where the model has a spring.
  static void validate(const SimParams& p) {
    Base::validate(p);
    requireRange("material.rollingParticle", p.material.rollingParticle, 0.0, false, kInf, true);
    requireRange("material.rollingCylinder", p.material.rollingCylinder, 0.0, false, kInf, true);
    requireRange("material.rollingFaceplate", p.material.rollingFaceplate, 0.0, false, kInf, true);
    if constexpr (Rolling::hasSpring) {
      const double period = periods(p).rollingSpring_s, limit = kTimeStepShare * period;
      if (p.integration.dt_s > limit)
        throw ParameterError("integration.dt_s", "value " + formatNumber(p.integration.dt_s) +
                                                     " s exceeds a tenth of the shortest rolling-spring period (" +
                                                     formatNumber(period) + " s): allowed range (0, " +
                                                     formatNumber(limit) + "]");
    }
  }
  static constexpr double kTimeStepShare = 0.1;  // the paper's rule, as the base laws'

  static CollisionPeriods periods(const SimParams& p) {
    CollisionPeriods c = Base::periods(p);
    if constexpr (Rolling::hasSpring)
      c.rollingSpring_s = contact::rollingSpringPeriod(p, [&](const PairType& t) { return Base::tangentialStiffness(p, t); });
    return c;
  }
  static std::vector<double> fingerprint(const SimParams& p) {
    std::vector<double> f = Base::fingerprint(p);
    f.insert(f.end(), {p.material.rollingParticle, p.material.rollingCylinder, p.material.rollingFaceplate});
    return f;
  }

  static void pair(const Coefficients& c, double term, double ri, double rj, const ContactPoint& p, History& h,
                   ContactForce& f) {
    // Through locals, not the members: see HistoryLayout (contact_law.h).
    typename Base::History base = h.base;
    typename Rolling::History rolling = h.rolling;
    Base::pair(c, term, ri, rj, p, base, f);
    Rolling::template couple<true>(p, f, rolling);
    h = History{base, rolling};
  }
  static void wall(const Coefficients& c, double m, double r, const ContactPoint& p, History& h, ContactForce& f) {
    typename Base::History base = h.base;
    typename Rolling::History rolling = h.rolling;
    Base::wall(c, m, r, p, base, f);
    Rolling::template couple<false>(p, f, rolling);
    h = History{base, rolling};
  }

  static double pairEnergy(const Coefficients& c, double mi, double mj, double ri, double rj, double delta,
                           const History& h) {
    double e = Base::pairEnergy(c, mi, mj, ri, rj, delta, h.base);
    if constexpr (Rolling::hasSpring)
      e += Rolling::energy(Base::pairTangentialStiffness(c, mi, mj, ri, rj, delta), h.rolling);
    return e;
  }
  static double wallEnergy(const Coefficients& c, double m, double r, double delta, const History& h) {
    double e = Base::wallEnergy(c, m, r, delta, h.base);
    if constexpr (Rolling::hasSpring) e += Rolling::energy(Base::wallTangentialStiffness(c, m, r, delta), h.rolling);
    return e;
  }
};

}  // namespace drumseg

// Registers the law `Base` with the rolling sub-model `Rolling` (one line, at namespace scope,
// beside a rolling model's type; law_engine.h must be included).
#define DRUMSEG_REGISTER_ROLLING(Base, Rolling)                                            \
  [[maybe_unused]] static const bool drumsegRollingRegistered_##Base##_##Rolling =       \
      ::drumseg::registerContactLaw(::drumseg::lawEntry<::drumseg::WithRolling<Base, Rolling>>())
