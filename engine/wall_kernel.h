// The wall kernel: gravity and the drum's walls (drum_walls.h) on one particle, with the
// contact law's wall force (contact_law.h); it starts the particle's force and torque of the
// step. Most particles touch no wall, hold no wall spring and are inside the drum: for them
// bodyForce sets gravity only, inline, after the walls' own touches() tests, so the fast path
// and the full one cannot disagree.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/contact_kinematics.h"
#include "engine/contact_law.h"
#include "engine/engine_core.h"

namespace drumseg {

// Gravity and every wall for particle i. Update: the wall histories (springs) are advanced (a
// step), else left as they are (the forces of a given state). Record: the contact forces are
// kept (tests).
template <ContactLaw Law, bool Update, bool Record>
[[gnu::noinline]] void wallAndBody(EngineCore& core, const typename Law::Coefficients& coef, std::size_t i) {
  constexpr int W = Law::kHistoryWidth;
  ParticleStore& ps = core.store;
  const SimParams& params = core.params;
  double* k = ps.record(i);
  const double x = k[0], y = k[1], z = k[2], r = k[3];
  const double m = ps.mass[i], omega = core.omegaDrum_radps;
  double fx = m * core.gravity[0], fy = m * core.gravity[1], fz = m * core.gravity[2];
  double tx = 0, ty = 0, tz = 0;
  if (core.walls.escaped(x, y, z))
    core.health.record(HealthLog::kEscaped, core.stepCount + 1, ps.idOf[i], -1, std::sqrt(x * x + y * y), std::abs(z));
  std::uint8_t mask = ps.wallMask[i];
  double* histories = &ps.wallXi[kWalls * W * i];
  double* recorded = Record ? &ps.wallRecord[kWallRecordSlots * i] : nullptr;
  const double limit = params.integration.maxOverlapFraction * r;
  core.walls.forEach([&](int w, const auto& wall) {
    double* xi = histories + W * w;
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << w);
    if (!wall.touches(x, y, z, r)) {
      if (Update && (mask & bit)) {  // a clear bit: the history is zero already
        for (int d = 0; d < W; ++d) xi[d] = 0.0;
        mask &= static_cast<std::uint8_t>(~bit);
      }
      if constexpr (Record) recorded[3 * w] = recorded[3 * w + 1] = recorded[3 * w + 2] = 0.0;
      return;
    }
    const WallContact c = wall.contact(x, y, z, r);
    if (c.delta > limit)
      core.health.record(HealthLog::kOverlap, core.stepCount + 1, ps.idOf[i], -1 - w, c.delta / r,
                         params.integration.maxOverlapFraction);
    double l = 0;
    const ContactPoint p =
        wallContact<Law::kCouple>(k, c, omega, wall.mu, wall.muRoll, params.integration.dt_s, l);
    typename Law::History h = loadHistory<typename Law::History>(histories, W * w);
    ContactForce f;
    Law::wall(coef, m, r, p, h, f);
    if constexpr (Update) {
      storeHistory(h, histories, W * w);
      mask |= bit;
    }
    const double fn = f.normal, ftx = f.tx, fty = f.ty, ftz = f.tz;
    fx += fn * p.nx + ftx;
    fy += fn * p.ny + fty;
    fz += fn * p.nz + ftz;
    // Paper eq. 7: T = L x F_t with L = -l n; then the law's couple.
    tx -= l * (p.ny * ftz - p.nz * fty);
    ty -= l * (p.nz * ftx - p.nx * ftz);
    tz -= l * (p.nx * fty - p.ny * ftx);
    if constexpr (Law::kCouple) {
      tx += f.mx;
      ty += f.my;
      tz += f.mz;
    }
    if constexpr (Record) {
      recorded[3 * w] = fn;
      recorded[3 * w + 1] = std::sqrt(ftx * ftx + fty * fty + ftz * ftz);
      recorded[3 * w + 2] = c.delta;
    }
  });
  k[kFrc] = fx;
  k[kFrc + 1] = fy;
  k[kFrc + 2] = fz;
  k[kTrq] = tx;
  k[kTrq + 1] = ty;
  k[kTrq + 2] = tz;
  ps.wallMask[i] = mask;
}

// Gravity and the walls for particle i, gravity alone inline where no wall acts.
template <ContactLaw Law, bool Update, bool Record>
inline void bodyForce(EngineCore& core, const typename Law::Coefficients& coef, std::size_t i) {
  if constexpr (!Record) {
    double* k = core.store.record(i);
    const bool busy = core.walls.anyTouch(k[0], k[1], k[2], k[3]) | (Update && core.store.wallMask[i] != 0);
    if (!busy) [[likely]] {
      const double m = core.store.mass[i];
      k[kFrc] = m * core.gravity[0];
      k[kFrc + 1] = m * core.gravity[1];
      k[kFrc + 2] = m * core.gravity[2];
      k[kTrq] = k[kTrq + 1] = k[kTrq + 2] = 0.0;
      return;
    }
  }
  wallAndBody<Law, Update, Record>(core, coef, i);
}

}  // namespace drumseg
