// The kinematics of one contact, for the pair kernel and the wall kernel alike: the normal,
// the overlap, the levers to the contact point in the middle of the overlap, the relative
// surface velocity at that point split into its normal and tangential parts, and, for a law
// with a couple (ContactLaw::kCouple), the relative rotation and the reduced radius R*.
//
// A particle's lever is L = -(r - delta/2) n (n into the particle). The relative surface
// velocity of particle i against its partner at the contact point c:
//   pair:  v_i - v_j - (l_i w_i + l_j w_j) x n;
//   wall:  v_i + w_i x (-l n) - Omega x c  (the drum turns as one rigid body about +z).
// Each keeps the order of operations it always had, so that a law's bits do not depend on
// where the kinematics live.
#pragma once

#include <cmath>

#include "engine/contact_law.h"
#include "engine/particle_store.h"
#include "engine/wall_contact.h"

namespace drumseg {

// A contact point from the overlap, the normal and the relative surface velocity v_r:
// v_n = v_r . n, v_t = v_r - v_n n. Every value is computed in a local and the struct is built
// once at the end: stores into the struct and loads back from it inside the vectorised loop keep
// GCC from vectorising it (the loop's locals become per-lane arrays).
// The relative rotation, R* and the rolling friction are those of a law with a couple (zero
// for the others).
[[gnu::always_inline]] inline ContactPoint contactPoint(double delta, double nx, double ny, double nz, double vrx,
                                                        double vry, double vrz, double mu, double dt, double wx,
                                                        double wy, double wz, double rStar, double muRoll) {
  const double vn = vrx * nx + vry * ny + vrz * nz;
  const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
  return ContactPoint{delta, nx, ny, nz, vn, vtx, vty, vtz, mu, dt, wx, wy, wz, rStar, muRoll};
}

// A pair contact.
struct PairContact {
  ContactPoint point;
  double ri, rj;  // radii (m)
  double li, lj;  // levers from each centre to the contact point (m)
};

// Records K (ParticleStore layout), particles i and j, touching. Indexed as K[kStride * i + d],
// the form in which GCC vectorises the loads as gathers.
template <bool Couple>
[[gnu::always_inline]] inline PairContact pairContact(const double* __restrict K, std::int32_t i, std::int32_t j,
                                                      double mu, double muRoll, double dt) {
  const std::int32_t a = kStride * i, b = kStride * j;
  const double dx = K[a] - K[b], dy = K[a + 1] - K[b + 1], dz = K[a + 2] - K[b + 2];
  const double ri = K[a + 3], rj = K[b + 3];
  const double rsum = ri + rj;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double invD = 1.0 / d;
  const double nx = dx * invD, ny = dy * invD, nz = dz * invD;  // from j to i
  const double delta = rsum - d;
  const double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
  const double sx = li * K[a + kOmg] + lj * K[b + kOmg];
  const double sy = li * K[a + kOmg + 1] + lj * K[b + kOmg + 1];
  const double sz = li * K[a + kOmg + 2] + lj * K[b + kOmg + 2];
  const double vrx = K[a + kVel] - K[b + kVel] - (sy * nz - sz * ny);
  const double vry = K[a + kVel + 1] - K[b + kVel + 1] - (sz * nx - sx * nz);
  const double vrz = K[a + kVel + 2] - K[b + kVel + 2] - (sx * ny - sy * nx);
  if constexpr (Couple) {
    const double wx = K[a + kOmg] - K[b + kOmg], wy = K[a + kOmg + 1] - K[b + kOmg + 1];
    const double wz = K[a + kOmg + 2] - K[b + kOmg + 2];
    return {contactPoint(delta, nx, ny, nz, vrx, vry, vrz, mu, dt, wx, wy, wz, ri * rj / rsum, muRoll), ri, rj, li, lj};
  }
  return {contactPoint(delta, nx, ny, nz, vrx, vry, vrz, mu, dt, 0.0, 0.0, 0.0, 0.0, 0.0), ri, rj, li, lj};
}

// A wall contact of record k (radius r = k[3]) with the wall's overlap and normal w; the lever
// from the centre to the contact point into `lever`.
template <bool Couple>
[[gnu::always_inline]] inline ContactPoint wallContact(const double* k, const WallContact& w, double omega, double mu,
                                                       double muRoll, double dt, double& lever) {
  const double x = k[0], y = k[1], r = k[3];
  const double nx = w.nx, ny = w.ny, nz = w.nz;
  const double l = r - 0.5 * w.delta;
  lever = l;
  const double cx = x - l * nx, cy = y - l * ny;
  const double vwx = -omega * cy, vwy = omega * cx;  // Omega x c
  const double wx = k[kOmg], wy = k[kOmg + 1], wz = k[kOmg + 2];
  const double vrx = k[kVel] - l * (wy * nz - wz * ny) - vwx;
  const double vry = k[kVel + 1] - l * (wz * nx - wx * nz) - vwy;
  const double vrz = k[kVel + 2] - l * (wx * ny - wy * nx);
  // A flat wall (the cylinder's curvature neglected: R/r >= 50 here): R* = r.
  if constexpr (Couple) return contactPoint(w.delta, nx, ny, nz, vrx, vry, vrz, mu, dt, wx, wy, wz - omega, r, muRoll);
  return contactPoint(w.delta, nx, ny, nz, vrx, vry, vrz, mu, dt, 0.0, 0.0, 0.0, 0.0, 0.0);
}

}  // namespace drumseg
