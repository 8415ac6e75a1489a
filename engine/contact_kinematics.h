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

// v_n = v_r . n and v_t = v_r - v_n n into p.
[[gnu::always_inline]] inline void splitRelativeVelocity(ContactPoint& p, double vrx, double vry, double vrz) {
  p.vn = vrx * p.nx + vry * p.ny + vrz * p.nz;
  p.vtx = vrx - p.vn * p.nx;
  p.vty = vry - p.vn * p.ny;
  p.vtz = vrz - p.vn * p.nz;
}

// A pair contact of the records ki, kj (ParticleStore layout), touching.
struct PairContact {
  ContactPoint point;
  double ri, rj;  // radii (m)
  double li, lj;  // levers from each centre to the contact point (m)
};

template <bool Couple>
[[gnu::always_inline]] inline PairContact pairContact(const double* ki, const double* kj, double mu, double muRoll,
                                                      double dt) {
  PairContact c;
  ContactPoint& p = c.point;
  const double dx = ki[0] - kj[0], dy = ki[1] - kj[1], dz = ki[2] - kj[2];
  c.ri = ki[3];
  c.rj = kj[3];
  const double rsum = c.ri + c.rj;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double invD = 1.0 / d;
  p.nx = dx * invD;  // from j to i
  p.ny = dy * invD;
  p.nz = dz * invD;
  p.delta = rsum - d;
  c.li = c.ri - 0.5 * p.delta;
  c.lj = c.rj - 0.5 * p.delta;
  const double sx = c.li * ki[kOmg] + c.lj * kj[kOmg];
  const double sy = c.li * ki[kOmg + 1] + c.lj * kj[kOmg + 1];
  const double sz = c.li * ki[kOmg + 2] + c.lj * kj[kOmg + 2];
  const double vrx = ki[kVel] - kj[kVel] - (sy * p.nz - sz * p.ny);
  const double vry = ki[kVel + 1] - kj[kVel + 1] - (sz * p.nx - sx * p.nz);
  const double vrz = ki[kVel + 2] - kj[kVel + 2] - (sx * p.ny - sy * p.nx);
  splitRelativeVelocity(p, vrx, vry, vrz);
  p.mu = mu;
  p.dt = dt;
  if constexpr (Couple) {
    p.wx = ki[kOmg] - kj[kOmg];
    p.wy = ki[kOmg + 1] - kj[kOmg + 1];
    p.wz = ki[kOmg + 2] - kj[kOmg + 2];
    p.rStar = c.ri * c.rj / rsum;
    p.muRoll = muRoll;
  }
  return c;
}

// A wall contact of record k (radius r = k[3]) with the wall's overlap and normal w.
template <bool Couple>
[[gnu::always_inline]] inline ContactPoint wallContact(const double* k, const WallContact& w, double omega, double mu,
                                                       double muRoll, double dt, double& lever) {
  ContactPoint p;
  const double x = k[0], y = k[1], r = k[3];
  p.delta = w.delta;
  p.nx = w.nx;
  p.ny = w.ny;
  p.nz = w.nz;
  const double l = r - 0.5 * w.delta;
  lever = l;
  const double cx = x - l * w.nx, cy = y - l * w.ny;
  const double vwx = -omega * cy, vwy = omega * cx;  // Omega x c
  const double wx = k[kOmg], wy = k[kOmg + 1], wz = k[kOmg + 2];
  const double vrx = k[kVel] - l * (wy * w.nz - wz * w.ny) - vwx;
  const double vry = k[kVel + 1] - l * (wz * w.nx - wx * w.nz) - vwy;
  const double vrz = k[kVel + 2] - l * (wx * w.ny - wy * w.nx);
  splitRelativeVelocity(p, vrx, vry, vrz);
  p.mu = mu;
  p.dt = dt;
  if constexpr (Couple) {
    p.wx = wx;
    p.wy = wy;
    p.wz = wz - omega;
    p.rStar = r;  // a flat wall (the cylinder's curvature neglected: R/r >= 50 here)
    p.muRoll = muRoll;
  }
  return p;
}

}  // namespace drumseg
