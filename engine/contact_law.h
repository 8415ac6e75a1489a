// Linear spring-dashpot contact law (paper eqs. 3-7, Table 1) as stateless inline kernels,
// shared by particle-particle and particle-wall contacts, the collision-period check and tests.
#pragma once

#include <cmath>
#include <numbers>

namespace drumseg::contact {

// Damping ratio of a linear spring-dashpot from the restitution e (Table 1):
// zeta = ln(1/e) / sqrt(pi^2 + ln^2(1/e)); eta = 2 zeta sqrt(m k). e = 1 gives zeta = 0.
inline double dampingRatio(double restitution) {
  const double l = std::log(1.0 / restitution);
  return l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// Damping coefficient eta = 2 sqrt(m k) ln(1/e) / sqrt(pi^2 + ln^2(1/e)) (Table 1), N s/m.
inline double dampingCoefficient(double mass_kg, double stiffness_Npm, double restitution) {
  return 2.0 * std::sqrt(mass_kg * stiffness_Npm) * dampingRatio(restitution);
}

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

// Tangential spring-dashpot-slider (eqs. 4-6) for one contact, history `xi` (m) in/out.
//  1. Rotate the stored spring into the current tangent plane keeping its length (the contact
//     frame turns as the particles roll and the contact moves).
//  2. Integrate the spring with the tangential relative velocity: xi += v_t dt.
//  3. Trial force F_t = -kt xi - eta_t v_t (eq. 4).
//  4. Coulomb slider (eqs. 5, 6): if |F_t| > mu |F_n| the force is scaled back onto the cone,
//     F_t = mu |F_n| F_trial/|F_trial|, and the spring is rescaled consistently,
//     xi = -(F_t + eta_t v_t) / kt (LAMMPS GRANULAR linear_history, Cundall-Strack). With
//     eta_t = 0 the direction is -xi/|xi| exactly as in eq. 6.
// `Update` = false evaluates the force without touching the history (force at a given state).
template <bool Update>
inline void tangentialForce(double* xi, double nx, double ny, double nz, double vtx, double vty,
                            double vtz, double kt, double etaT, double muFn, double dt,
                            double& ftx, double& fty, double& ftz) {
  double sx = xi[0], sy = xi[1], sz = xi[2];
  const double sn = sx * nx + sy * ny + sz * nz;
  if (sn != 0.0) {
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
  ftx = -kt * sx - etaT * vtx;
  fty = -kt * sy - etaT * vty;
  ftz = -kt * sz - etaT * vtz;
  const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  if (ft2 > muFn * muFn) {
    const double scale = muFn / std::sqrt(ft2);
    ftx *= scale;
    fty *= scale;
    ftz *= scale;
    const double invKt = 1.0 / kt;
    sx = -(ftx + etaT * vtx) * invKt;
    sy = -(fty + etaT * vty) * invKt;
    sz = -(ftz + etaT * vtz) * invKt;
  }
  if constexpr (Update) {
    xi[0] = sx;
    xi[1] = sy;
    xi[2] = sz;
  }
}

// tangentialForce<true> without branches, for the vectorised pair loop: every branch is a
// select of values computed on both sides, so the result is bit for bit the same as above.
inline void tangentialForceSelect(double& hx, double& hy, double& hz, double nx, double ny,
                                  double nz, double vtx, double vty, double vtz, double kt,
                                  double etaT, double muFn, double dt, double& ftx, double& fty,
                                  double& ftz) {
  double sx = hx, sy = hy, sz = hz;
  const double sn = sx * nx + sy * ny + sz * nz;
  const double old2 = sx * sx + sy * sy + sz * sz;
  const bool turn = sn != 0.0;
  const double px = sx - sn * nx, py = sy - sn * ny, pz = sz - sn * nz;
  const double new2 = px * px + py * py + pz * pz;
  const bool rescale = turn && new2 > 0.0;
  const double keep = rescale ? std::sqrt(old2 / (rescale ? new2 : 1.0)) : 1.0;
  sx = turn ? px * keep : sx;  // px * 1.0 == px when only projected
  sy = turn ? py * keep : sy;
  sz = turn ? pz * keep : sz;
  sx += vtx * dt;
  sy += vty * dt;
  sz += vtz * dt;
  ftx = -kt * sx - etaT * vtx;
  fty = -kt * sy - etaT * vty;
  ftz = -kt * sz - etaT * vtz;
  const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  const bool slide = ft2 > muFn * muFn;
  const double scale = slide ? muFn / std::sqrt(slide ? ft2 : 1.0) : 1.0;
  ftx = slide ? ftx * scale : ftx;
  fty = slide ? fty * scale : fty;
  ftz = slide ? ftz * scale : ftz;
  const double invKt = 1.0 / kt;
  hx = slide ? -(ftx + etaT * vtx) * invKt : sx;
  hy = slide ? -(fty + etaT * vty) * invKt : sy;
  hz = slide ? -(ftz + etaT * vtz) * invKt : sz;
}

}  // namespace drumseg::contact
