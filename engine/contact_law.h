// What a contact law is to the engine (a policy type, resolved at compile time so that the
// pair kernel stays one vectorised loop), and the sub-models the laws share.
//
// In the spirit of LAMMPS's GranularModel, a law composes normal, damping and tangential
// sub-models; here it is a type the kernels are instantiated for (law_engine.h), never a
// virtual call per contact. A law `L` provides (the concept ContactLaw below checks it):
//   L::kName                       its registry name (`contact.model`, and `+rolling` for a
//                                  law with a rolling sub-model, with_rolling.h);
//   L::History, L::kHistoryWidth, L::kHistorySwap
//                                  a contact's history (a struct: tangential spring, rolling
//                                  spring, ...), how many doubles it is, and the factor each is
//                                  multiplied by when i and j swap (-1 for a vector that flips
//                                  with the normal, +1 for one that does not); the neighbour
//                                  list, the wall slots, the pair buffers and the checkpoint
//                                  take their sizes from it;
//   L::kCouple                     whether the law returns a couple (a rolling torque) beside
//                                  its force; only then do the kernels compute the relative
//                                  rotation and R* and add the couple (contact_kinematics.h);
//   L::Coefficients, L::coefficients(params)
//                                  what the kernels need, from the material, once per run;
//   L::validate(params)            its own keys and the time-step rule (ParameterError);
//   L::periods(params)             the collision periods the time-step rule uses;
//   L::fingerprint(params)         its parameters, which a checkpoint must agree on;
//   L::pairTerm(c, mi, mj)         a per-entry constant of the neighbour list (e.g. an
//                                  effective mass), computed at each rebuild;
//   L::pair(c, term, ri, rj, p, h, f), L::wall(c, m, r, p, h, f)
//                                  the force of one contact: normal magnitude, tangential
//                                  vector (and with kCouple the couple on the particle) into f,
//                                  its history h updated;
//   L::pairEnergy(...), L::wallEnergy(...)
//                                  the elastic energy stored in one contact.
// pair() runs inside the vectorised loop: no branch (selects), no call that is not inlined.
// Adding a law: one file with the type, and one registration (contact_model.h).
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <numbers>
#include <string_view>
#include <vector>

#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg {

// One contact as the kernels see it.
struct ContactPoint {
  double delta;          // overlap (m), > 0
  double nx, ny, nz;     // unit normal into the particle (from j to i, or from the wall)
  double vn;             // relative normal velocity at the contact point (m/s), < 0 approaching
  double vtx, vty, vtz;  // relative tangential velocity at the contact point (m/s)
  double mu;             // sliding friction of the pair (particle-particle, or the wall's)
  double dt;             // time step (s)
  // Laws with kCouple only (else left unset): the relative rotation w_i - w_j (a wall:
  // w_i - Omega z, the drum turns), the reduced radius R* = ri rj / (ri + rj) (a wall: r_i),
  // and the rolling friction coefficient of the pair or the wall.
  double wx, wy, wz;     // rad/s
  double rStar;          // m
  double muRoll;         // dimensionless
};

struct Spring {
  double x, y, z;  // tangential spring (m), lab frame
};

// No history (a law or sub-model that keeps none).
struct NoHistory {};

// A law's history is a struct with named fields (`L::History`: a Spring, NoHistory, or a
// composition, with_rolling.h), never an array, and it is built by initialisation, never
// assigned member by member through a reference: the kernels' loop is vectorised only while its
// per-contact locals are plain values. HistoryLayout<T> moves one between the list's arrays
// (value d of a contact at h[at + d * stride], indexed from the array's base: GCC vectorises
// those loads as gathers, not loads through a pointer to the contact) and the struct; a new
// history type adds its own.
template <class T>
struct HistoryLayout;

template <>
struct HistoryLayout<Spring> {
  static Spring load(const double* h, std::size_t at, std::size_t stride) {
    return {h[at], h[at + stride], h[at + 2 * stride]};
  }
  static void store(const Spring& s, double* h, std::size_t at, std::size_t stride) {
    h[at] = s.x;
    h[at + stride] = s.y;
    h[at + 2 * stride] = s.z;
  }
};

template <>
struct HistoryLayout<NoHistory> {
  static NoHistory load(const double*, std::size_t, std::size_t) { return {}; }
  static void store(const NoHistory&, double*, std::size_t, std::size_t) {}
};

template <class T>
inline T loadHistory(const double* h, std::size_t at, std::size_t stride = 1) {
  return HistoryLayout<T>::load(h, at, stride);
}
template <class T>
inline void storeHistory(const T& history, double* h, std::size_t at, std::size_t stride = 1) {
  HistoryLayout<T>::store(history, h, at, stride);
}

struct ContactForce {
  double normal;         // magnitude along n (N), >= 0
  double tx, ty, tz;     // tangential force on the particle (N)
  double kt;             // the tangential stiffness the law used (N/m), for a rolling spring
  double mx, my, mz;     // kCouple: the couple on the particle (N m), e.g. rolling resistance
};

template <class L>
concept ContactLaw = requires(const SimParams& p, const typename L::Coefficients& c, const ContactPoint& pt,
                              typename L::History& h, ContactForce& f, double x, double* store) {
  { L::kName } -> std::convertible_to<std::string_view>;
  { L::kHistoryWidth } -> std::convertible_to<int>;
  { L::kHistorySwap } -> std::convertible_to<std::array<double, L::kHistoryWidth>>;
  { L::kCouple } -> std::convertible_to<bool>;
  { L::coefficients(p) } -> std::same_as<typename L::Coefficients>;
  L::validate(p);
  { L::periods(p) } -> std::same_as<CollisionPeriods>;
  { L::fingerprint(p) } -> std::same_as<std::vector<double>>;
  { L::pairTerm(c, x, x) } -> std::same_as<double>;
  L::pair(c, x, x, x, pt, h, f);
  L::wall(c, x, x, pt, h, f);
  { L::pairEnergy(c, x, x, x, x, x, h) } -> std::same_as<double>;
  { L::wallEnergy(c, x, x, x, h) } -> std::same_as<double>;
  { loadHistory<typename L::History>(store, 0) } -> std::same_as<typename L::History>;
  storeHistory(h, store, 0);
};

namespace contact {

// Damping ratio of a spring-dashpot from the restitution e (paper Table 1):
// zeta = ln(1/e) / sqrt(pi^2 + ln^2(1/e)); e = 1 gives zeta = 0.
inline double dampingRatio(double restitution) {
  const double l = std::log(1.0 / restitution);
  return l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// A spring-dashpot-slider in the tangent plane (paper eqs. 4-6 for the tangential spring; the
// rolling spring of with_rolling.h the same with the rolling velocity), spring h in/out:
//  1. rotate the stored spring into the current tangent plane keeping its length (the contact
//     frame turns as the particles roll and the contact moves);
//  2. integrate it with the relative velocity in the plane: h += v_t dt;
//  3. trial force F_t = -kt h - eta_t v_t (eq. 4);
//  4. Coulomb slider (eqs. 5, 6): if |F_t| > mu |F_n| the force is scaled back onto the cone,
//     F_t = mu |F_n| F_trial/|F_trial|, and the spring rescaled consistently,
//     h = -(F_t + eta_t v_t) / kt (LAMMPS GRANULAR linear_history, Cundall-Strack). With
//     eta_t = 0 the direction is -h/|h| exactly as in eq. 6.
// Branchless: every branch a select of values computed on both sides (the vectorised pair
// kernel); the branching form (the scalar wall kernel) gives the same bits.
template <bool Branchless>
inline void cappedSpring(Spring& h, double nx, double ny, double nz, double vtx, double vty, double vtz, double dt,
                         double kt, double etaT, double muFn, double& fxOut, double& fyOut, double& fzOut) {
  double sx = h.x, sy = h.y, sz = h.z;
  const double sn = sx * nx + sy * ny + sz * nz;
  if constexpr (Branchless) {
    const double old2 = sx * sx + sy * sy + sz * sz;
    const bool turn = sn != 0.0;
    const double px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
    const double new2 = px * px + py * py + pz * pz;
    const bool rescale = turn && new2 > 0.0;
    const double keep = rescale ? std::sqrt(old2 / (rescale ? new2 : 1.0)) : 1.0;
    sx = turn ? px * keep : sx;  // px * 1.0 == px when only projected
    sy = turn ? py * keep : sy;
    sz = turn ? pz * keep : sz;
  } else if (sn != 0.0) {
    const double old2 = sx * sx + sy * sy + sz * sz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const double new2 = sx * sx + sy * sy + sz * sz;
    if (new2 > 0.0) {
      const double keep = std::sqrt(old2 / new2);
      sx *= keep;
      sy *= keep;
      sz *= keep;
    }
  }
  sx += vtx * dt;
  sy += vty * dt;
  sz += vtz * dt;
  double ftx = -kt * sx - etaT * vtx;
  double fty = -kt * sy - etaT * vty;
  double ftz = -kt * sz - etaT * vtz;
  const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  const bool slide = ft2 > muFn * muFn;
  if (Branchless || slide) {
    const double scale = slide ? muFn / std::sqrt(slide ? ft2 : 1.0) : 1.0;
    ftx = slide ? ftx * scale : ftx;
    fty = slide ? fty * scale : fty;
    ftz = slide ? ftz * scale : ftz;
    const double invKt = 1.0 / kt;
    sx = slide ? -(ftx + etaT * vtx) * invKt : sx;
    sy = slide ? -(fty + etaT * vty) * invKt : sy;
    sz = slide ? -(ftz + etaT * vtz) * invKt : sz;
  }
  h = {sx, sy, sz};
  fxOut = ftx;
  fyOut = fty;
  fzOut = ftz;
}

// The sub-models the base laws (linear_law.h, hertz_mindlin_law.h) are composed of; each law
// gives them its stiffness and damping (which Table 1 ties to the pair's effective mass).
//
// Normal: a spring-dashpot without attraction, F_n = max(0, kn delta - eta_n v_n) (paper eq. 3;
// Hertz's kn depends on delta). No history.
struct SpringDashpotNormal {
  static double force(double kn, double etaN, const ContactPoint& p) {
    const double fn = kn * p.delta - etaN * p.vn;
    return fn < 0.0 ? 0.0 : fn;
  }
};

// Tangential (paper eqs. 4-6): cappedSpring on the tangential relative velocity with the
// Coulomb limit mu |F_n|. Its history is the spring, which flips when i and j swap (it is
// i's spring relative to j, and n flips with it).
struct CoulombTangential {
  using History = Spring;
  static constexpr int kHistoryWidth = 3;
  static constexpr std::array<double, 3> kHistorySwap = {-1.0, -1.0, -1.0};
  template <bool Branchless>
  static void force(Spring& h, const ContactPoint& p, double kt, double etaT, double muFn, ContactForce& f) {
    f.kt = kt;
    cappedSpring<Branchless>(h, p.nx, p.ny, p.nz, p.vtx, p.vty, p.vtz, p.dt, kt, etaT, muFn, f.tx, f.ty, f.tz);
  }
};

// Both: the normal force, then the tangential one limited by it.
template <bool Branchless>
inline void springDashpotSlider(double kn, double kt, double etaN, double etaT, const ContactPoint& p,
                                Spring& h, ContactForce& f) {
  f.normal = SpringDashpotNormal::force(kn, etaN, p);
  CoulombTangential::force<Branchless>(h, p, kt, etaT, p.mu * f.normal, f);
}

}  // namespace contact
}  // namespace drumseg
