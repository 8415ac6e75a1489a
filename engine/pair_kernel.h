// The pair kernel: the forces of the particle-particle contacts of one x slab, in chunks of
// whole particles (at most PairBuffers::kChunk entries), three passes per chunk:
//  1. the distance test over the chunk's half-list entries, branch-free (AVX-512 where there
//     is one): the touching entries go to contact slots, the others' springs are cleared;
//  2. the contact law on the slots, padded to whole vectors, no branch: vectorised, compiled
//     for AVX-512, AVX2 and the baseline and picked at run time (GCC target_clones);
//  3. forces, torques and springs written back in list order, so that every sum is formed in
//     the order of a plain loop over the list (for i: for k: f_i += f; F_j -= f; F_i += f_i).
// -ffp-contract=off and correctly rounded + - * / sqrt make every instruction set give the
// same bits. Templated on the contact law (contact_law.h); the law-free passes are in
// pair_kernel.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/contact_kinematics.h"
#include "engine/contact_law.h"
#include "engine/engine_core.h"
#include "engine/pair_buffers.h"

namespace drumseg {

// Pass 1 over the list entries k0..k1-1 (row[k - k0] is the particle of entry k): every entry
// is written to the next contact slot, which is kept (m advances) when the spheres touch; the
// other entries are listed in `clear`. Returns m. `portable`: the scalar pass even where the
// AVX-512 one would run (both give the same slots).
int distancePass(const double* __restrict P, const std::int32_t* __restrict row, const std::int32_t* __restrict nb,
                 std::int32_t k0, std::int32_t k1, std::int32_t* __restrict slotK, std::int32_t* __restrict slotI,
                 std::int32_t* __restrict slotJ, std::int32_t* __restrict clear, int& nClearOut, bool portable);

// Pass 3 for the m slots of the chunk of particles i0..i0+nParticles-1 (Update: the width
// history values of each slot back to the list too).
template <bool Update>
void scatterPass(PairBuffers& b, int m, std::int32_t i0, int nParticles, double* K, double* H, int width);

// Inputs of pass 2 for the slots of one chunk.
struct ContactLawArgs {
  const double* K;   // records (ParticleStore layout)
  const double* PM;  // per list entry: the law's pair term
  const double* H;   // per list entry: the law's history, width values each
  const std::int32_t* slotI;
  const std::int32_t* slotJ;
  const std::int32_t* slotK;
  double* out;         // PairBuffers::field(0)
  std::size_t stride;  // PairBuffers::capacity
  double dt, mu, muRoll;
};

// Pass 2: the kinematics of each slot (contact_kinematics.h), the law's force (and couple),
// the torques (paper eq. 7: T = L x F_t, plus the law's couple). Branch-free, so that it
// vectorises.
template <ContactLaw Law>
[[gnu::always_inline]] inline void contactLawBody(const ContactLawArgs& a, const typename Law::Coefficients& coef,
                                                  int m) {
  constexpr int W = Law::kHistoryWidth;
  const double* __restrict K = a.K;
  const double* __restrict PM = a.PM;
  const double* __restrict H = a.H;
  const std::int32_t* __restrict slotI = a.slotI;
  const std::int32_t* __restrict slotJ = a.slotJ;
  const std::int32_t* __restrict slotK = a.slotK;
  double* __restrict hA = a.out + PairBuffers::history(0) * a.stride;
  double* __restrict fxA = a.out + PairBuffers::Fx * a.stride;
  double* __restrict fyA = a.out + PairBuffers::Fy * a.stride;
  double* __restrict fzA = a.out + PairBuffers::Fz * a.stride;
  double* __restrict tixA = a.out + PairBuffers::Tix * a.stride;
  double* __restrict tiyA = a.out + PairBuffers::Tiy * a.stride;
  double* __restrict tizA = a.out + PairBuffers::Tiz * a.stride;
  double* __restrict tjxA = a.out + PairBuffers::Tjx * a.stride;
  double* __restrict tjyA = a.out + PairBuffers::Tjy * a.stride;
  double* __restrict tjzA = a.out + PairBuffers::Tjz * a.stride;
  double* __restrict deltaA = a.out + PairBuffers::Delta * a.stride;
  double* __restrict minRA = a.out + PairBuffers::MinR * a.stride;
  const std::size_t stride = a.stride;
  const double dt = a.dt, mu = a.mu, muRoll = a.muRoll;
  const typename Law::Coefficients lc = coef;  // a local copy: its fields stay in registers
  // ivdep, not omp simd: under omp simd GCC turns every per-contact struct whose address a law
  // takes (the history, the force) into a per-lane array before inlining, and then vectorised
  // the laws with a couple not at all; the slots of one chunk never alias (a contact a slot).
#pragma GCC ivdep
  for (int c = 0; c < m; ++c) {
    const std::int32_t pi = slotI[c], pj = slotJ[c], k = slotK[c];
    const PairContact q = pairContact<Law::kCouple>(K, pi, pj, mu, muRoll, dt);
    const double nx = q.point.nx, ny = q.point.ny, nz = q.point.nz, li = q.li, lj = q.lj;
    typename Law::History h = loadHistory<typename Law::History>(H, W * k);
    ContactForce f;
    Law::pair(lc, PM[k], q.ri, q.rj, q.point, h, f);
    const double fn = f.normal, ftx = f.tx, fty = f.ty, ftz = f.tz;
    storeHistory(h, hA, c, stride);
    fxA[c] = fn * nx + ftx;
    fyA[c] = fn * ny + fty;
    fzA[c] = fn * nz + ftz;
    // eq. 7 for both: T_i = (-li n) x F_t, T_j = (lj n) x (-F_t) (pass 3 subtracts these);
    // the law's couple M acts on i and -M on j.
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    if constexpr (Law::kCouple) {
      tixA[c] = li * cx - f.mx;
      tiyA[c] = li * cy - f.my;
      tizA[c] = li * cz - f.mz;
      tjxA[c] = lj * cx + f.mx;
      tjyA[c] = lj * cy + f.my;
      tjzA[c] = lj * cz + f.mz;
    } else {
      tixA[c] = li * cx;
      tiyA[c] = li * cy;
      tizA[c] = li * cz;
      tjxA[c] = lj * cx;
      tjyA[c] = lj * cy;
      tjzA[c] = lj * cz;
    }
    deltaA[c] = q.point.delta;
    minRA[c] = std::min(q.ri, q.rj);
  }
}

// Runtime dispatch (GCC, x86-64, a build without -march): the same source for AVX-512, AVX2 and
// the SSE2 baseline. Defined where the engine is built with DRUMSEG_ENGINE_CLONES; a law
// compiled elsewhere (a test's) gets the baseline only.
#if defined(DRUMSEG_ENGINE_CLONES) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define DRUMSEG_CONTACT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DRUMSEG_CONTACT_CLONES
#endif

// flatten: the law's functions are inlined into every clone (without it GCC left them calls in
// the AVX2 and AVX-512 clones, which then did not vectorise).
template <ContactLaw Law>
DRUMSEG_CONTACT_CLONES [[gnu::flatten]] void contactLawKernel(const ContactLawArgs& a, const typename Law::Coefficients& coef, int m) {
  contactLawBody<Law>(a, coef, m);
}

inline bool anyOverlap(const double* __restrict delta, const double* __restrict minR, double fraction, int m) {
  bool any = false;
  for (int c = 0; c < m; ++c) any |= delta[c] > fraction * minR[c];
  return any;
}

// The pair forces of slab s (writes slabs s and s + 1); see the top of the file.
template <ContactLaw Law, bool Update>
void pairSlab(EngineCore& core, const typename Law::Coefficients& coef, int s, PairBuffers& b) {
  NeighbourList& list = core.list;
  const std::vector<std::int32_t>& slabBegin = list.slabBegin;
  if (slabBegin[s] == slabBegin[s + 1]) return;  // also: no particles, kin.data() null
  const SimParams& params = core.params;
  double* kin = core.store.kin.data();
  const double overlapFraction = params.integration.maxOverlapFraction;
  std::int32_t* slotK = b.k.data();
  std::int32_t* slotI = b.i.data();
  std::int32_t* slotJ = b.j.data();
  std::int32_t* clear = b.clear.data();
  std::int32_t* row = b.row.data();
  const std::int32_t* OFF = list.offset.data();
  double* H = list.hist.data();
  constexpr int W = Law::kHistoryWidth;
  ContactLawArgs law;
  law.K = kin;
  law.PM = list.pairTerm.data();
  law.H = H;
  law.slotI = slotI;
  law.slotJ = slotJ;
  law.slotK = slotK;
  law.out = b.field(0);
  law.stride = b.capacity;
  law.dt = params.integration.dt_s;
  law.mu = params.material.muParticle;
  law.muRoll = params.material.rollingParticle;
  const double* deltaA = b.field(PairBuffers::Delta);
  const double* minRA = b.field(PairBuffers::MinR);
  const std::int32_t end = slabBegin[s + 1];
  std::int32_t i = slabBegin[s];
  while (i < end) {
    // The chunk: whole particles, at most kChunk entries (or one particle with more) and
    // kChunk particles.
    const std::int32_t i0 = i, k0 = OFF[i];
    ++i;
    while (i < end && OFF[i + 1] - k0 <= PairBuffers::kChunk && i - i0 < PairBuffers::kChunk) ++i;
    const std::int32_t k1 = OFF[i];
    // The particle of each entry, in whole vectors: a particle's stores past its own entries
    // are overwritten by the next particles'.
    for (std::int32_t p = i0; p < i; ++p)
      for (std::int32_t e = OFF[p] - k0; e < OFF[p + 1] - k0; e += PairBuffers::kPad)
        for (int u = 0; u < PairBuffers::kPad; ++u) row[e + u] = p;
    // Pass 1.
    int nClear = 0;
    const int m = distancePass(kin, row, list.nbr.data(), k0, k1, slotK, slotI, slotJ,
                               clear, nClear, core.portableDistance);
    if constexpr (Update) {
      for (int q = 0; q < nClear; ++q)
        for (int d = 0; d < W; ++d) H[W * clear[q] + d] = 0.0;
    }
    // Pass 2, on whole vectors: the slots past m repeat the first contact (their results are
    // not used), so no scalar remainder loop runs.
    const int mPad = (m + PairBuffers::kPad - 1) & ~(PairBuffers::kPad - 1);
    for (int c = m; c < mPad; ++c) {
      slotK[c] = slotK[0];
      slotI[c] = slotI[0];
      slotJ[c] = slotJ[0];
    }
    contactLawKernel<Law>(law, coef, mPad);
    // Pass 3: health (rare), then the sums.
    if (anyOverlap(deltaA, minRA, overlapFraction, m)) [[unlikely]] {
      for (int c = 0; c < m; ++c)
        if (deltaA[c] > overlapFraction * minRA[c]) {
          const std::int32_t p = slotI[c], j = slotJ[c];
          const auto& idOf = core.store.idOf;
          core.health.record(HealthLog::kOverlap, core.health.pairStep, std::min(idOf[p], idOf[j]),
                             std::max(idOf[p], idOf[j]), deltaA[c] / minRA[c], overlapFraction);
        }
    }
    scatterPass<Update>(b, m, i0, i - i0, kin, H, W);
  }
}

}  // namespace drumseg
