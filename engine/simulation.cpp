// The DEM engine: spheres in a rotating drum, linear spring-dashpot contacts (paper eqs. 1-7).
//
// Data model. Particles live in structure-of-arrays in an internal order that is re-sorted by
// cell (x slab outermost) at every neighbour rebuild; idOf_/indexOf_ map internal index <-> id.
// The neighbour list is a flat half list (CSR: offset per particle, neighbour indices), every
// pair once with j > i, within r_i + r_j + skin; tangential springs live beside it and are
// carried across rebuilds through the old list (looked up by the pair's old indices). Wall
// springs are per particle (cylinder, back, front), 3 doubles each, and travel with the
// particle.
//
// Order of one step (velocity Verlet, kick-drift-kick, translation and rotation):
//   v += F/m dt/2, w += T/I dt/2; x += v dt; drum angle += Omega dt;
//   rebuild if any particle moved more than skin/2 since the last build;
//   F = m g + walls + pairs (history updated with the half-step velocities, as LAMMPS does);
//   v += F/m dt/2, w += T/I dt/2; health check.
// Inside one step(n) call the last line is done together with the next step's first line,
// slab by slab, as soon as a slab's forces are complete (see sweep()).
//
// Threads without write conflicts: the half list only reaches from a cell's x slab into the
// same or the next slab, so pair(s), the pairs of slab s, writes slabs s and s+1 only. Every
// particle's force is summed in the order of a loop over slabs in two colours (even slabs,
// then odd slabs), an order fixed by the slab structure alone, whichever thread does which
// slab. The result is bitwise the same for any thread count.
#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "engine/contact_law.h"
#include "engine/huge_page_allocator.h"
#include "engine/simulation.h"
#include "engine/simulation_access.h"

namespace drumseg {
namespace {

constexpr int kWalls = 3;  // cylinder, back (z = -L/2), front (z = +L/2)
// Particle record layout (Simulation::Impl::kin): x y z r | v | w | F | T, 16 doubles.
constexpr int kStride = 16, kVel = 4, kOmg = 7, kFrc = 10, kTrq = 13;

// Cell of a coordinate u in cell widths, clamped to [0, n): clamped before the conversion, as
// converting a double outside int's range (a bead blown to 1e287 m before the health check
// stops the run, found by fuzz_checkpoint) is undefined. Values in range convert as before.
inline int cellIndex(double u, int n) {
  if (!(u >= 0.0)) return 0;  // NaN too
  if (u >= static_cast<double>(n)) return n - 1;
  return static_cast<int>(u);
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// First problem found: the earliest step, then the kind with the highest rank, then the lowest
// id.
struct HealthFlag {
  std::int64_t step = 0;
  int rank = 0;  // 0 ok, 1 overlap, 2 escaped, 3 non-finite
  std::int64_t id = std::numeric_limits<std::int64_t>::max();
  std::int64_t otherId = -1;  // particle id, or -1-wall for a wall
  double value = 0, limit = 0;
};

// Per-thread scratch of the pair loop: one slot per contact of a chunk, structure of arrays
// (the contact's entry and particles, outputs of the contact law). Sized once; it only grows
// when a rebuild finds a particle with more list entries than before.
struct PairBuffers {
  enum Field {
    Hx, Hy, Hz, Fx, Fy, Fz, Tix, Tiy, Tiz, Tjx, Tjy, Tjz, Delta, MinR, kFields
  };
  static constexpr int kChunk = 256;  // entries per chunk (plus one particle's): ~L1 size
  static constexpr int kPad = 8;      // the contact law runs on multiples of 8 slots (AVX-512)
  std::size_t capacity = 0;           // slots per field
  std::vector<double> data;
  std::vector<std::int32_t> k, i, j, clear;
  std::vector<std::int32_t> row;  // the particle of each entry of the chunk
  std::vector<double> acc;  // 6 per particle of a chunk: its own force and torque sums
  void ensure(int maxRowEntries) {
    const std::size_t want = kChunk + static_cast<std::size_t>(maxRowEntries) + kPad;
    if (want <= capacity) return;
    capacity = (want + 7) & ~std::size_t{7};
    data.assign(capacity * kFields, 0.0);
    k.assign(capacity, 0);
    i.assign(capacity, 0);
    j.assign(capacity, 0);
    clear.assign(capacity, 0);
    row.assign(capacity + kPad, 0);
    acc.assign(6 * static_cast<std::size_t>(kChunk), 0.0);
  }
  double* field(int q) { return data.data() + q * capacity; }
};

// Inputs of the contact law for the slots of one chunk (see Simulation::Impl::pairSlab).
struct ContactLawArgs {
  const double* P;   // x, y, z, r per particle
  const double* V;   // velocity
  const double* W;   // angular velocity
  const double* PM;  // pair mass term per list entry
  const double* H;   // tangential springs per list entry
  const std::int32_t* slotI;
  const std::int32_t* slotJ;
  const std::int32_t* slotK;
  double* out;        // PairBuffers::field(0)
  std::size_t stride; // PairBuffers::capacity
  double dt, mu, knFixed, ktFixed, ktOverKn, knPerMass, etaNPerMass, etaTPerMass, etaNCoef, etaTCoef;
};

// Pass 2 of the pair loop: the contact law (eqs. 3-7) for slots 0..m-1, the same arithmetic in
// the same order as the scalar law, branch-free so that it vectorises.
template <bool PerPair>
[[gnu::always_inline]] inline void contactLawBody(const ContactLawArgs& a, int m) {
  const double* __restrict P = a.P;
  const double* __restrict V = a.V;
  const double* __restrict W = a.W;
  const double* __restrict PM = a.PM;
  const double* __restrict H = a.H;
  const std::int32_t* __restrict slotI = a.slotI;
  const std::int32_t* __restrict slotJ = a.slotJ;
  const std::int32_t* __restrict slotK = a.slotK;
  double* __restrict hxA = a.out + PairBuffers::Hx * a.stride;
  double* __restrict hyA = a.out + PairBuffers::Hy * a.stride;
  double* __restrict hzA = a.out + PairBuffers::Hz * a.stride;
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
  const double dt = a.dt, mu = a.mu, knFixed = a.knFixed, ktFixed = a.ktFixed;
  const double ktOverKn = a.ktOverKn, knPM = a.knPerMass, etaNPM = a.etaNPerMass;
  const double etaTPM = a.etaTPerMass, etaNC = a.etaNCoef, etaTC = a.etaTCoef;
#pragma omp simd
for (int c = 0; c < m; ++c) {
  const std::int32_t pi = slotI[c], pj = slotJ[c], k = slotK[c];
  const double dx = P[kStride * pi] - P[kStride * pj], dy = P[kStride * pi + 1] - P[kStride * pj + 1];
  const double dz = P[kStride * pi + 2] - P[kStride * pj + 2];
  const double ri = P[kStride * pi + 3], rj = P[kStride * pj + 3];
  const double rsum = ri + rj;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double invD = 1.0 / d;
  const double nx = dx * invD, ny = dy * invD, nz = dz * invD;  // from j to i
  const double delta = rsum - d;
  // Levers to the contact point in the middle of the overlap.
  const double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
  const double sx = li * W[kStride * pi] + lj * W[kStride * pj];
  const double sy = li * W[kStride * pi + 1] + lj * W[kStride * pj + 1];
  const double sz = li * W[kStride * pi + 2] + lj * W[kStride * pj + 2];
  // Relative surface velocity at the contact: v_i - v_j - (li w_i + lj w_j) x n.
  const double vrx = V[kStride * pi] - V[kStride * pj] - (sy * nz - sz * ny);
  const double vry = V[kStride * pi + 1] - V[kStride * pj + 1] - (sz * nx - sx * nz);
  const double vrz = V[kStride * pi + 2] - V[kStride * pj + 2] - (sx * ny - sy * nx);
  const double vn = vrx * nx + vry * ny + vrz * nz;
  double kn, kt, etaN, etaT;
  if constexpr (PerPair) {
    const double mEff = PM[k];
    kn = knPM * mEff;
    kt = ktOverKn * kn;
    etaN = etaNPM * mEff;
    etaT = etaTPM * mEff;
  } else {
    kn = knFixed;
    kt = ktFixed;
    const double sm = PM[k];  // sqrt(mi mj / (mi + mj))
    etaN = etaNC * sm;  // Table 1, m = mi mj / (mi + mj)
    etaT = etaTC * sm;  // Table 1, m = (2/7) mi mj / (mi + mj)
  }
  double fn = kn * delta - etaN * vn;  // eq. 3, no attraction
  fn = fn < 0.0 ? 0.0 : fn;
  const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
  double ftx, fty, ftz, hx = H[3 * k], hy = H[3 * k + 1], hz = H[3 * k + 2];
  contact::tangentialForceSelect(hx, hy, hz, nx, ny, nz, vtx, vty, vtz, kt, etaT, mu * fn, dt,
                                 ftx, fty, ftz);
  hxA[c] = hx;
  hyA[c] = hy;
  hzA[c] = hz;
  fxA[c] = fn * nx + ftx;
  fyA[c] = fn * ny + fty;
  fzA[c] = fn * nz + ftz;
  // eq. 7 for both: T_i = (-li n) x F_t, T_j = (lj n) x (-F_t).
  const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  tixA[c] = li * cx;
  tiyA[c] = li * cy;
  tizA[c] = li * cz;
  tjxA[c] = lj * cx;
  tjyA[c] = lj * cy;
  tjzA[c] = lj * cz;
  deltaA[c] = delta;
  minRA[c] = std::min(ri, rj);
}
}

// Runtime dispatch (GCC, x86-64, a build without -march): the same source for AVX-512, AVX2 and
// the SSE2 baseline. -ffp-contract=off forbids FMA, and +, -, *, / and sqrt are correctly
// rounded in every set, so all clones give the same bits.
#if defined(DRUMSEG_ENGINE_CLONES) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__AVX2__)
#define DRUMSEG_CONTACT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DRUMSEG_CONTACT_CLONES
#endif

DRUMSEG_CONTACT_CLONES void contactLawFixed(const ContactLawArgs& a, int m) { contactLawBody<false>(a, m); }
DRUMSEG_CONTACT_CLONES void contactLawPerPair(const ContactLawArgs& a, int m) { contactLawBody<true>(a, m); }

// A sweep's signal between threads, one cache line each.
struct alignas(64) EpochFlag {
  std::atomic<std::int64_t> epoch{0};
};

// One segment of a sweep (Simulation::Impl::sweep), reset before each.
struct SweepSegment {
  std::atomic<int> claims{0};                  // even slabs claimed, both ends together
  std::atomic<int> arrived{0};                 // roles that ran out of work
  alignas(64) std::atomic<int> pairsDone[2]{};  // per role (up, down): even pairs done
  EpochFlag bottomDone;                        // this sweep's pair(bottom) is done
};

// Spins until done() holds: the waits of a sweep are a few microseconds, unless the other
// thread's core was taken away (more threads than cores), when the core is handed on.
template <class Done>
inline void spinUntil(Done done) {
  for (int spins = 0; !done(); ++spins) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
    if (spins > 4096) std::this_thread::yield();
  }
}

constexpr int kPrefetchAhead = 16;  // list entries
// Particles per piece of work in the per-particle pass that starts a step() call: handed out
// dynamically, so a thread whose core is shared with another process does less of it.
constexpr int kParticleChunk = 1024;

// Pass 1 of the pair loop over the list entries k0..k1-1: the distance test, branch-free. Every
// entry is written to the next contact slot, which is kept (m advances) when the spheres
// touch; the other entries are listed in `clear` (their springs are reset). Returns m.
// row[k - k0] is the particle of entry k (the chunk's rows, built by pairSlab).
inline int distancePassScalar(const double* __restrict P, const std::int32_t* __restrict row,
                        const std::int32_t* __restrict nb, std::int32_t k0, std::int32_t k1,
                        std::int32_t* __restrict slotK, std::int32_t* __restrict slotI,
                        std::int32_t* __restrict slotJ, std::int32_t* __restrict clear,
                        int& nClearOut) {
  int m = 0, nClear = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    // The partner's record a few entries ahead: slab s+1 is not in cache yet.
    __builtin_prefetch(P + kStride * nb[std::min(k + kPrefetchAhead, k1 - 1)]);
    const std::int32_t pi = row[k - k0], j = nb[k];
    const double dx = P[kStride * pi] - P[kStride * j], dy = P[kStride * pi + 1] - P[kStride * j + 1];
    const double dz = P[kStride * pi + 2] - P[kStride * j + 2];
    const double rsum = P[kStride * pi + 3] + P[kStride * j + 3];
    const double d2 = dx * dx + dy * dy + dz * dz;
    slotK[m] = k;
    slotI[m] = pi;
    slotJ[m] = j;
    clear[nClear] = k;
    const bool touch = d2 < rsum * rsum;
    m += touch;
    nClear += !touch;
  }
  nClearOut = nClear;
  return m;
}

#if defined(DRUMSEG_ENGINE_CLONES) && defined(__x86_64__) && defined(__GNUC__)
#define DRUMSEG_DISTANCE_AVX512 1
// The same test on 8 entries at a time: gathers of both records, the same arithmetic in the
// same order (no FMA), and compress-stores of the kept and the cleared entries in list order.
__attribute__((target("avx512f"))) int distancePassAvx512(
    const double* __restrict P, const std::int32_t* __restrict row, const std::int32_t* __restrict nb,
    std::int32_t k0, std::int32_t k1, std::int32_t* __restrict slotK, std::int32_t* __restrict slotI,
    std::int32_t* __restrict slotJ, std::int32_t* __restrict clear, int& nClearOut) {
  int m = 0, nClear = 0;
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // A masked gather with a zero source: the plain one leaves GCC 12 warning about its
  // undefined source.
#define DRUMSEG_GATHER(offset, base) _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, offset, base, 8)
  std::int32_t k = k0;
  for (; k + 8 <= k1; k += 8) {
    for (int q = 0; q < 8; ++q) __builtin_prefetch(P + kStride * nb[std::min(k + kPrefetchAhead + q, k1 - 1)]);
    const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + (k - k0)));
    const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(nb + k));
    const __m256i oi = _mm256_slli_epi32(vi, 4), oj = _mm256_slli_epi32(vj, 4);  // kStride = 16
    const __m512d dx = _mm512_sub_pd(DRUMSEG_GATHER(oi, P), DRUMSEG_GATHER(oj, P));
    const __m512d dy = _mm512_sub_pd(DRUMSEG_GATHER(oi, P + 1), DRUMSEG_GATHER(oj, P + 1));
    const __m512d dz = _mm512_sub_pd(DRUMSEG_GATHER(oi, P + 2), DRUMSEG_GATHER(oj, P + 2));
    const __m512d rsum = _mm512_add_pd(DRUMSEG_GATHER(oi, P + 3), DRUMSEG_GATHER(oj, P + 3));
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __mmask8 touch = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rsum, rsum), _CMP_LT_OQ);
    const __m512i vk = _mm512_castsi256_si512(_mm256_add_epi32(_mm256_set1_epi32(k), lane));
    _mm512_mask_compressstoreu_epi32(slotK + m, touch, vk);
    _mm512_mask_compressstoreu_epi32(slotI + m, touch, _mm512_castsi256_si512(vi));
    _mm512_mask_compressstoreu_epi32(slotJ + m, touch, _mm512_castsi256_si512(vj));
    _mm512_mask_compressstoreu_epi32(clear + nClear, static_cast<__mmask8>(~touch), vk);
    const int kept = __builtin_popcount(touch);
    m += kept;
    nClear += 8 - kept;
  }
  int tailClear = 0;
  const int tail = distancePassScalar(P, row + (k - k0), nb, k, k1, slotK + m, slotI + m, slotJ + m, clear + nClear, tailClear);
  nClearOut = nClear + tailClear;
  return m + tail;
}
#undef DRUMSEG_GATHER
#endif

// row[0..k1-k0) holds the particle of entries k0..k1-1.
inline int distancePass(const double* __restrict P, const std::int32_t* __restrict row,
                        const std::int32_t* __restrict nb, std::int32_t k0, std::int32_t k1,
                        std::int32_t* __restrict slotK, std::int32_t* __restrict slotI,
                        std::int32_t* __restrict slotJ, std::int32_t* __restrict clear,
                        int& nClearOut, [[maybe_unused]] bool portable) {
#ifdef DRUMSEG_DISTANCE_AVX512
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512 && !portable) return distancePassAvx512(P, row, nb, k0, k1, slotK, slotI, slotJ, clear, nClearOut);
#endif
  return distancePassScalar(P, row, nb, k0, k1, slotK, slotI, slotJ, clear, nClearOut);
}

inline bool anyOverlap(const double* __restrict delta, const double* __restrict minR,
                       double fraction, int m) {
  bool any = false;
  for (int c = 0; c < m; ++c) any |= delta[c] > fraction * minR[c];
  return any;
}

// Pass 3: forces and torques back to the particles, springs back to the list. Particle i's own
// sums run over its contacts in list order, starting from zero, and are added to its record
// after the chunk; j's share is subtracted in list order. Segmented sums without a branch:
// `acc` restarts at each new i and its running value is stored for i (the last store wins).
// Since j > i for every entry, this is the order of the plain loop
//   for i: { for k: { fi += f; F[j] -= f; }  F[i] += fi; }
template <bool Update>
inline void scatterOut(const std::int32_t* __restrict slotI, const std::int32_t* __restrict slotJ,
                       const std::int32_t* __restrict slotK, const double* __restrict out,
                       std::size_t stride, double* __restrict acc, int m, std::int32_t i0, int nParticles,
                       double* __restrict K, double* __restrict H) {
  const double* __restrict fx = out + PairBuffers::Fx * stride;
  const double* __restrict fy = out + PairBuffers::Fy * stride;
  const double* __restrict fz = out + PairBuffers::Fz * stride;
  const double* __restrict tix = out + PairBuffers::Tix * stride;
  const double* __restrict tiy = out + PairBuffers::Tiy * stride;
  const double* __restrict tiz = out + PairBuffers::Tiz * stride;
  const double* __restrict tjx = out + PairBuffers::Tjx * stride;
  const double* __restrict tjy = out + PairBuffers::Tjy * stride;
  const double* __restrict tjz = out + PairBuffers::Tjz * stride;
  const double* __restrict hx = out + PairBuffers::Hx * stride;
  const double* __restrict hy = out + PairBuffers::Hy * stride;
  const double* __restrict hz = out + PairBuffers::Hz * stride;
  for (int q = 0; q < 6 * nParticles; ++q) acc[q] = 0.0;
  double ax = 0, ay = 0, az = 0, bx = 0, by = 0, bz = 0;
  std::int32_t prev = -1;
  for (int c = 0; c < m; ++c) {
    const std::int32_t p = slotI[c], j = slotJ[c];
    const bool same = p == prev;
    prev = p;
    ax = (same ? ax : 0.0) + fx[c];
    ay = (same ? ay : 0.0) + fy[c];
    az = (same ? az : 0.0) + fz[c];
    bx = (same ? bx : 0.0) - tix[c];
    by = (same ? by : 0.0) - tiy[c];
    bz = (same ? bz : 0.0) - tiz[c];
    double* a = acc + 6 * (p - i0);
    a[0] = ax;
    a[1] = ay;
    a[2] = az;
    a[3] = bx;
    a[4] = by;
    a[5] = bz;
    double* kj = K + kStride * j;
    kj[kFrc] -= fx[c];
    kj[kFrc + 1] -= fy[c];
    kj[kFrc + 2] -= fz[c];
    kj[kTrq] -= tjx[c];
    kj[kTrq + 1] -= tjy[c];
    kj[kTrq + 2] -= tjz[c];
    if constexpr (Update) {
      const std::int32_t k = slotK[c];
      H[3 * k] = hx[c];
      H[3 * k + 1] = hy[c];
      H[3 * k + 2] = hz[c];
    }
  }
  for (int q = 0; q < nParticles; ++q) {
    double* ki = K + kStride * (i0 + q);
    const double* a = acc + 6 * q;
    ki[kFrc] += a[0];
    ki[kFrc + 1] += a[1];
    ki[kFrc + 2] += a[2];
    ki[kTrq] += a[3];
    ki[kTrq + 1] += a[4];
    ki[kTrq + 2] += a[5];
  }
}

template <bool Update>
inline void scatterPass(PairBuffers& b, int m, std::int32_t i0, int nParticles, double* K, double* H) {
  scatterOut<Update>(b.i.data(), b.j.data(), b.k.data(), b.field(0), b.capacity, b.acc.data(), m, i0,
                     nParticles, K, H);
}

}  // namespace

struct Simulation::Impl {
  SimParams params;
  int threads = 1;

  // Derived constants.
  double gravity[3] = {0, 0, 0};
  double omegaDrum_radps = 0;
  double zeta = 0;             // damping ratio from the restitution (Table 1)
  double etaNCoef = 0;         // fixed stiffness: eta_n = etaNCoef sqrt(m)
  double etaTCoef = 0;         // fixed stiffness: eta_t = etaTCoef sqrt(m)
  double knPerMass = 0;        // collision-time mode: kn = knPerMass m
  double etaNPerMass = 0;      // collision-time mode: eta_n = etaNPerMass m
  double etaTPerMass = 0;      // collision-time mode: eta_t = etaTPerMass m
  bool perPairStiffness = false;

  // Particles, internal order.
  // One 128-byte record per particle (two cache lines) with all the pair loop and the
  // integrator read and write: x, y, z, radius, velocity, angular velocity, force (incl.
  // gravity) and torque of the last step; offsets kVel, kOmg, kFrc, kTrq.
  HugeArray<double> kin;
  HugeArray<double> mass, invMass, invInertia;
  HugeArray<double> sqrtMass;  // for the wall damping, sqrt(mi)
  std::vector<Species> species;
  std::vector<std::int32_t> idOf;     // internal index -> id
  std::vector<std::int32_t> indexOf;  // id -> internal index
  // x, y, z per particle at the last rebuild: the reference of the skin test.
  HugeArray<double> built;
  HugeArray<double> wallXi;           // 3 walls x 3 doubles per particle
  HugeArray<std::uint8_t> wallMask;   // bit w: the spring of wall w may be non-zero

  // Neighbour list (valid while listValid).
  HugeArray<std::int32_t> nbrOffset;  // n + 1
  HugeArray<std::int32_t> nbr;
  HugeArray<double> hist;             // 3 per entry: spring of i relative to j
  HugeArray<double> pairMass;         // per entry: sqrt(mEff) (fixed k) or mEff (per pair)
  std::vector<std::int32_t> slabBegin;  // particle index range of each x slab
  std::vector<int> sweepBegin;          // slab segments of a sweep (derived)
  std::vector<SweepSegment> segments;
  std::int64_t sweepEpoch = 0;
  int maxRowEntries = 0;                // most list entries of one particle
  std::vector<PairBuffers> pairBuffers; // per thread
  bool listValid = false;
  bool forcesValid = false;
  // addParticle appends particles, so the list of the particles before it stays valid for
  // finding their springs again at the next rebuild (listValid is false meanwhile).
  bool historyKept = false;
  std::int64_t rebuilds = 0;
  double rebuildSeconds = 0;  // wall time in rebuild(), for the benchmark

  // Scratch reused across rebuilds (no allocation in the steady state).
  std::vector<std::int32_t> cellOf, cellStart, perm;
  HugeArray<std::int32_t> prevOffset, prevNbr;  // the list before the rebuild, old indices
  HugeArray<double> prevHist;
  std::vector<std::int32_t> scratchI;
  HugeArray<double> scanPoints;  // x, y, z, r per particle: the compact input of the candidate scan
  // The rebuild's second copy of every per-particle array: it permutes into these and swaps.
  struct Spares {
    HugeArray<double> kin, wallXi, mass, invMass, invInertia, sqrtMass;
    std::vector<Species> species;
    std::vector<std::int32_t> idOf;
    HugeArray<std::uint8_t> wallMask;
    std::vector<double> wallRecord;
  } spares;
  std::vector<std::vector<std::int32_t>> slabNbr, slabCount;
  std::vector<std::vector<double>> slabHist;
  std::vector<std::int32_t> slabEntries;  // entries found in each slab (slabNbr has slack)
  int gridNx = 1, gridNy = 1, gridNz = 1;
  double cellX = 1, cellY = 1, cellZ = 1;

  // Wall force record (tests).
  bool recordWall = false;
  bool portableDistance = false;  // tests: the scalar distance pass even where AVX-512 is there
  std::vector<double> wallRecord;  // 3 walls x (normal, tangential, overlap) per particle

  std::int64_t stepCount = 0;
  double time_s = 0;
  double angle_rad = 0;

  HealthFlag flag;
  // The step a problem found in the pairs or the second half kick belongs to: the running one
  // (stepCount) in a sweep, the first one (stepCount + 1) in computeInitialForces. Problems of
  // walls and gravity always belong to the step the positions are advanced into, stepCount + 1.
  std::int64_t flagStepPair = 0;

  explicit Impl(const SimParams& p) : params(p) {
    params.validate();
    threads = p.integration.threads > 0 ? p.integration.threads : omp_get_max_threads();
    gravity[1] = -p.integration.gravity_mps2;
    setRpm(p.drum.rpm);
    const double e = p.material.restitution;
    zeta = contact::dampingRatio(e);
    perPairStiffness = p.contact.collisionTime_s > 0.0;
    etaNCoef = 2.0 * zeta * std::sqrt(p.contact.kn_Npm);
    etaTCoef = 2.0 * zeta * std::sqrt(p.contact.kt_Npm * 2.0 / 7.0);
    if (perPairStiffness) {
      knPerMass = contact::stiffnessForPeriod(1.0, p.contact.collisionTime_s, e);
      etaNPerMass = 2.0 * zeta * std::sqrt(knPerMass);
      etaTPerMass = 2.0 * zeta * std::sqrt(p.contact.ktOverKn * knPerMass * 2.0 / 7.0);
    }
  }

  void setRpm(double rpm) {
    if (!(rpm >= 0.0) || !std::isfinite(rpm))
      throw ParameterError("drum.rpm", "value " + fmt(rpm) + " is outside the allowed range [0, inf)");
    params.drum.rpm = rpm;
    omegaDrum_radps = rpm * 2.0 * std::numbers::pi / 60.0;
  }

  std::size_t n() const { return mass.size(); }

  // One field of the particle records as a plain array (checkpoint format), and back.
  std::vector<double> unpack(int offset, int width) const {
    std::vector<double> out(width * n());
    for (std::size_t i = 0; i < n(); ++i)
      for (int d = 0; d < width; ++d) out[width * i + d] = kin[kStride * i + offset + d];
    return out;
  }
  void pack(const std::vector<double>& in, int offset, int width) {
    for (std::size_t i = 0; i < n(); ++i)
      for (int d = 0; d < width; ++d) kin[kStride * i + offset + d] = in[width * i + d];
  }

  void record(int rank, std::int64_t step, std::int64_t id, std::int64_t other, double value, double limit) {
#pragma omp critical(drumseg_health)
    {
      const bool first = flag.rank == 0 || step < flag.step ||
                         (step == flag.step && (rank > flag.rank || (rank == flag.rank && id < flag.id)));
      if (first) flag = HealthFlag{step, rank, id, other, value, limit};
    }
  }

  // ---------------------------------------------------------------- neighbour list

  void rebuild() {
    const std::size_t np = n();
    // The old list (in the old order) is where the springs are found again.
    std::int32_t prevN = 0;
    if (listValid || historyKept) {
      prevOffset.swap(nbrOffset);
      prevNbr.swap(nbr);
      prevHist.swap(hist);
      prevN = static_cast<std::int32_t>(prevOffset.size()) - 1;
    }
    ++rebuilds;
    const double startTime = omp_get_wtime();

    // Grid over the drum's bounding box: cells at least one cutoff wide in x and y (an x slab
    // of cells is the unit of the thread colouring) and half a cutoff in z, where the drum is
    // thin and a z column of cells is one contiguous index range.
    double rMax = 0;
    const std::int64_t npi = static_cast<std::int64_t>(np);
#pragma omp parallel for schedule(static) reduction(max : rMax) num_threads(threads)
    for (std::int64_t i = 0; i < npi; ++i) rMax = std::max(rMax, kin[kStride * i + 3]);
    const double cutoff = 2.0 * rMax + params.integration.skin_m;
    const double R = params.drum.radius_m, L = params.drum.length_m;
    gridNx = std::max(1, static_cast<int>(2.0 * R / cutoff));
    gridNy = gridNx;
    gridNz = std::max(1, static_cast<int>(2.0 * L / cutoff));
    cellX = 2.0 * R / gridNx;
    cellY = 2.0 * R / gridNy;
    cellZ = L / gridNz;
    const int nCells = gridNx * gridNy * gridNz;

    // Stable counting sort by cell: spatial order for locality, and slabs for the colouring.
    cellOf.resize(np);
    cellStart.assign(nCells + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < npi; ++i) {
      const int ix = cellIndex((kin[kStride * i] + R) / cellX, gridNx);
      const int iy = cellIndex((kin[kStride * i + 1] + R) / cellY, gridNy);
      const int iz = cellIndex((kin[kStride * i + 2] + 0.5 * L) / cellZ, gridNz);
      cellOf[i] = (ix * gridNy + iy) * gridNz + iz;
    }
    for (std::size_t i = 0; i < np; ++i) ++cellStart[cellOf[i] + 1];
    for (int c = 0; c < nCells; ++c) cellStart[c + 1] += cellStart[c];
    perm.resize(np);
    scratchI.assign(cellStart.begin(), cellStart.end() - 1);
    for (std::size_t i = 0; i < np; ++i) perm[scratchI[cellOf[i]]++] = static_cast<std::int32_t>(i);

    // Every per-particle array in one pass (into the spares, then swapped).
    Spares& b = spares;
    b.kin.resize(kin.size());
    b.wallXi.resize(wallXi.size());
    b.mass.resize(np);
    b.invMass.resize(np);
    b.invInertia.resize(np);
    b.sqrtMass.resize(np);
    b.species.resize(np);
    b.idOf.resize(np);
    b.wallMask.resize(np);
    if (recordWall) b.wallRecord.resize(wallRecord.size());
    built.resize(3 * np);
    scanPoints.resize(4 * np);
    const bool rec = recordWall;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < npi; ++i) {
      const std::int64_t q = perm[i];
      std::copy_n(&kin[kStride * q], kStride, &b.kin[kStride * i]);
      std::copy_n(&wallXi[3 * kWalls * q], 3 * kWalls, &b.wallXi[3 * kWalls * i]);
      b.mass[i] = mass[q];
      b.invMass[i] = invMass[q];
      b.invInertia[i] = invInertia[q];
      b.sqrtMass[i] = sqrtMass[q];
      b.species[i] = species[q];
      b.idOf[i] = idOf[q];
      b.wallMask[i] = wallMask[q];
      indexOf[idOf[q]] = static_cast<std::int32_t>(i);
      if (rec) std::copy_n(&wallRecord[3 * kWalls * q], 3 * kWalls, &b.wallRecord[3 * kWalls * i]);
      std::copy_n(&kin[kStride * q], 3, &built[3 * i]);
      std::copy_n(&kin[kStride * q], 4, &scanPoints[4 * i]);
    }
    kin.swap(b.kin);
    wallXi.swap(b.wallXi);
    mass.swap(b.mass);
    invMass.swap(b.invMass);
    invInertia.swap(b.invInertia);
    sqrtMass.swap(b.sqrtMass);
    species.swap(b.species);
    idOf.swap(b.idOf);
    wallMask.swap(b.wallMask);
    if (rec) wallRecord.swap(b.wallRecord);

    // Half list per x slab, in parallel; springs found again in the old list.
    const int slabCells = gridNy * gridNz;
    slabBegin.resize(gridNx + 1);
    for (int s = 0; s <= gridNx; ++s) slabBegin[s] = cellStart[s * slabCells];
    slabNbr.resize(gridNx);
    slabCount.resize(gridNx);
    slabHist.resize(gridNx);
    slabEntries.assign(gridNx, 0);
    const double skin = params.integration.skin_m;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int s = 0; s < gridNx; ++s) {
      buildSlab(s, skin, rMax);
      findSprings(s, prevN);
    }

    nbrOffset.resize(np + 1);
    nbrOffset[0] = 0;
    std::size_t total = 0;
    for (int s = 0; s < gridNx; ++s) {
      for (std::size_t q = 0; q < slabCount[s].size(); ++q) {
        total += slabCount[s][q];
        nbrOffset[slabBegin[s] + q + 1] = static_cast<std::int32_t>(total);
      }
    }
    if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw std::runtime_error("neighbour list exceeds 2^31 entries");
    nbr.resize(total);
    hist.resize(3 * total);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int s = 0; s < gridNx; ++s) {
      const std::size_t at = nbrOffset[slabBegin[s]];
      std::copy(slabNbr[s].begin(), slabNbr[s].begin() + slabEntries[s], nbr.begin() + at);
      std::copy(slabHist[s].begin(), slabHist[s].begin() + 3 * slabEntries[s], hist.begin() + 3 * at);
    }
    listValid = true;
    historyKept = false;
    deriveFromList();
    rebuildSeconds += omp_get_wtime() - startTime;
  }

  // What the list implies: the pair mass terms (once per rebuild: computing them per contact
  // and step, a division and a root, measured 1.5-4% slower than reading them) and the
  // threads' slab ranges. The row of each entry is not stored: pairSlab writes it per chunk.
  void deriveFromList() {
    const std::int64_t np = static_cast<std::int64_t>(n());
    pairMass.resize(nbr.size());
    maxRowEntries = 0;
    for (std::int64_t i = 0; i < np; ++i) maxRowEntries = std::max(maxRowEntries, nbrOffset[i + 1] - nbrOffset[i]);
    const bool pp = perPairStiffness;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < np; ++i)
      for (std::int32_t k = nbrOffset[i]; k < nbrOffset[i + 1]; ++k) {
        const double mi = mass[i], mj = mass[nbr[k]];
        const double mEff = mi * mj / (mi + mj);
        pairMass[k] = pp ? mEff : std::sqrt(mEff);
      }
    computeSweepRanges();
  }

  // The half list of slab s. A forward cell is scanned only if its box comes nearer to i than
  // r_i + r_max + skin (a small bead reaches few of the 13 cells sized for two big ones). The
  // boundary used is always the one i's cell shares with that cell, so a particle clamped into
  // an edge cell lies beyond it; the margin covers the rounding of the cell assignment.
  // Candidates are read from the compact `scanPoints` and appended without a branch (the slot is
  // kept when they are in range), so slabNbr has slack beyond slabEntries[s].
  void buildSlab(int s, double skin, double rMax) {
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    const double margin = 1e-9 * (R + halfL);
    auto& out = slabNbr[s];
    auto& cnt = slabCount[s];
    cnt.assign(slabBegin[s + 1] - slabBegin[s], 0);
    const double* __restrict X = scanPoints.data();
    std::size_t used = 0;
    for (int iy = 0; iy < gridNy; ++iy) {
      for (int iz = 0; iz < gridNz; ++iz) {
        const int c = (s * gridNy + iy) * gridNz + iz;
        for (std::int32_t i = cellStart[c]; i < cellStart[c + 1]; ++i) {
          const std::size_t before = used;
          const double xi = X[4 * i], yi = X[4 * i + 1], zi = X[4 * i + 2], ri = X[4 * i + 3];
          const double reach = ri + rMax + skin + margin, reach2 = reach * reach;
          // Squared distance from i to the neighbour slab, row and layer (0 for its own).
          const double gx = std::max(0.0, (-R + (s + 1) * cellX) - xi);
          const double gyLo = std::max(0.0, yi - (-R + iy * cellY));
          const double gyHi = std::max(0.0, (-R + (iy + 1) * cellY) - yi);
          const double zBottom = -halfL + iz * cellZ;  // of i's cell
          const double gz[5] = {std::max(0.0, zi - (zBottom - cellZ)), std::max(0.0, zi - zBottom), 0.0,
                                std::max(0.0, (zBottom + cellZ) - zi), std::max(0.0, (zBottom + 2.0 * cellZ) - zi)};
          const double ax2[2] = {0.0, gx * gx};
          const double ay2[3] = {gyLo * gyLo, 0.0, gyHi * gyHi};
          const double az2[5] = {gz[0] * gz[0], gz[1] * gz[1], 0.0, gz[3] * gz[3], gz[4] * gz[4]};
          // The candidate ranges: the rest of i's own cell, then the forward cells (dx, dy in
          // -1..1, dz in -2..2, positive linear offset) that i can reach. Cells are stored z
          // fastest, so the reachable cells of one (dx, dy) column are one index range: at most
          // 5 ranges, long ones (a short loop per cell mispredicts its exit every time).
          std::int32_t rb[5], re[5];
          int nr = 0;
          std::size_t bound = 0;
          for (int dxs = 0; dxs <= 1; ++dxs) {
            const int jx = s + dxs;
            if (jx >= gridNx) continue;
            for (int dys = (dxs ? -1 : 0); dys <= 1; ++dys) {
              const int jy = iy + dys;
              if (jy < 0 || jy >= gridNy) continue;
              const bool own = dxs == 0 && dys == 0;
              int zLo = 3, zHi = -3;  // reachable dz of this column
              for (int dzs = own ? 1 : -2; dzs <= 2; ++dzs) {
                const int jz = iz + dzs;
                if (jz < 0 || jz >= gridNz) continue;
                if (ax2[dxs] + ay2[dys + 1] + az2[dzs + 2] >= reach2) continue;
                zLo = std::min(zLo, dzs);
                zHi = std::max(zHi, dzs);
              }
              const int col = (jx * gridNy + jy) * gridNz;
              if (own) {
                rb[nr] = i + 1;  // the rest of i's own cell, then dz = +1, +2 if reachable
                re[nr] = cellStart[zHi > 0 ? col + iz + zHi + 1 : c + 1];
              } else {
                if (zLo > zHi) continue;
                rb[nr] = cellStart[col + iz + zLo];
                re[nr] = cellStart[col + iz + zHi + 1];
              }
              bound += re[nr] - rb[nr];
              ++nr;
            }
          }
          if (out.size() < used + bound) out.resize(std::max(2 * out.size(), used + bound + 1024));
          std::int32_t* __restrict o = out.data();
          for (int q = 0; q < nr; ++q) {
            for (std::int32_t j = rb[q]; j < re[q]; ++j) {
              const double dx = xi - X[4 * j], dy = yi - X[4 * j + 1], dz = zi - X[4 * j + 2];
              const double rc = ri + X[4 * j + 3] + skin;
              o[used] = j;
              used += dx * dx + dy * dy + dz * dz < rc * rc;
            }
          }
          cnt[i - slabBegin[s]] = static_cast<std::int32_t>(used - before);
        }
      }
    }
    slabEntries[s] = static_cast<std::int32_t>(used);
  }

  // The springs of slab s's new entries, from the old list: a pair (a, b) in the new order was
  // (perm[a], perm[b]) before, stored once in the row of the lower old index as the spring of
  // that particle relative to the other. Particles barely move between rebuilds, so the old
  // rows are visited almost in order. Old indices >= prevN are particles added since.
  void findSprings(int s, std::int32_t prevN) {
    auto& hs = slabHist[s];
    const std::size_t used = static_cast<std::size_t>(slabEntries[s]);
    if (hs.size() < 3 * used) hs.resize(std::max(2 * hs.size(), 3 * used));
    const std::int32_t* nb = slabNbr[s].data();
    const std::int32_t* cnt = slabCount[s].data();
    std::size_t q = 0;
    for (std::int32_t i = slabBegin[s]; i < slabBegin[s + 1]; ++i) {
      const std::int32_t oi = perm[i];
      for (std::int32_t e = 0; e < cnt[i - slabBegin[s]]; ++e, ++q) {
        const std::int32_t oj = perm[nb[q]];
        const std::int32_t lo = std::min(oi, oj), hi = std::max(oi, oj);
        double* h = &hs[3 * q];
        h[0] = h[1] = h[2] = 0.0;
        if (hi >= prevN) continue;
        for (std::int32_t m = prevOffset[lo]; m < prevOffset[lo + 1]; ++m) {
          if (prevNbr[m] != hi) continue;
          const double* v = &prevHist[3 * m];
          // A zero spring stays +0 (no -0 from the sign), as a fresh contact's.
          if (v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0) {
            const double sign = oi == lo ? 1.0 : -1.0;
            for (int d = 0; d < 3; ++d) h[d] = sign * v[d];
          }
          break;
        }
      }
    }
  }

  // ---------------------------------------------------------------- forces

  // Gravity and the walls for particle i; initialises frc/trq. Most particles touch no wall,
  // hold no wall spring and are inside the drum: gravity only, inline, with the same tests
  // (the same expressions) as wallAndBody.
  template <bool PerPair, bool Update, bool Record>
  inline void bodyForce(std::size_t i, double R, double halfL) {
    if constexpr (!Record) {
      const double x = kin[kStride * i], y = kin[kStride * i + 1], z = kin[kStride * i + 2], r = kin[kStride * i + 3];
      const double rho2 = x * x + y * y;
      const double inner = R - r;
      const bool busy = (rho2 > R * R) | (std::abs(z) > halfL) | (rho2 > inner * inner) |
                        (r - (z + halfL) > 0.0) | (r - (halfL - z) > 0.0) |
                        (Update && wallMask[i] != 0);
      if (!busy) [[likely]] {
        const double m = mass[i];
        kin[kStride * i + kFrc] = m * gravity[0];
        kin[kStride * i + kFrc + 1] = m * gravity[1];
        kin[kStride * i + kFrc + 2] = m * gravity[2];
        kin[kStride * i + kTrq] = kin[kStride * i + kTrq + 1] = kin[kStride * i + kTrq + 2] = 0.0;
        return;
      }
    }
    wallAndBody<PerPair, Update, Record>(i);
  }

  // Gravity and the three walls for particle i; initialises frc/trq.
  template <bool PerPair, bool Update, bool Record>
  [[gnu::noinline]] void wallAndBody(std::size_t i) {
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    const double dt = params.integration.dt_s;
    const double x = kin[kStride * i], y = kin[kStride * i + 1], z = kin[kStride * i + 2], r = kin[kStride * i + 3];
    const double m = mass[i];
    double fx = m * gravity[0], fy = m * gravity[1], fz = m * gravity[2];
    double tx = 0, ty = 0, tz = 0;
    double kn, kt, etaN, etaT;
    if constexpr (PerPair) {
      kn = knPerMass * m;
      kt = params.contact.ktOverKn * kn;
      etaN = etaNPerMass * m;
      etaT = etaTPerMass * m;
    } else {
      kn = params.contact.kn_Npm;
      kt = params.contact.kt_Npm;
      const double sm = sqrtMass[i];
      etaN = etaNCoef * sm;
      etaT = etaTCoef * sm;
    }
    const double rho2 = x * x + y * y;
    if (rho2 > R * R || std::abs(z) > halfL) {
      record(2, stepCount + 1, idOf[i], -1, std::sqrt(rho2), std::abs(z));
    }
    std::uint8_t mask = wallMask[i];
    const double limit = params.integration.maxOverlapFraction * r;
    for (int w = 0; w < kWalls; ++w) {
      double delta, nx, ny, nz;
      double mu;
      if (w == 0) {
        const double inner = R - r;
        if (!(rho2 > inner * inner)) {
          if (Update && (mask & 1u)) {  // a clear bit: the spring is zero already
            wallXi[9 * i] = wallXi[9 * i + 1] = wallXi[9 * i + 2] = 0.0;
            mask &= ~1u;
          }
          if constexpr (Record) wallRecord[9 * i] = wallRecord[9 * i + 1] = wallRecord[9 * i + 2] = 0.0;
          continue;
        }
        const double rho = std::sqrt(rho2);
        delta = r + rho - R;
        // Normal from the wall into the particle: towards the axis.
        nx = -x / rho;
        ny = -y / rho;
        nz = 0.0;
        mu = params.material.muCylinder;
      } else {
        delta = w == 1 ? r - (z + halfL) : r - (halfL - z);
        if (!(delta > 0.0)) {
          if (Update && (mask & (1u << w))) {
            wallXi[9 * i + 3 * w] = wallXi[9 * i + 3 * w + 1] = wallXi[9 * i + 3 * w + 2] = 0.0;
            mask &= ~(1u << w);
          }
          if constexpr (Record) wallRecord[9 * i + 3 * w] = wallRecord[9 * i + 3 * w + 1] = wallRecord[9 * i + 3 * w + 2] = 0.0;
          continue;
        }
        nx = 0.0;
        ny = 0.0;
        nz = w == 1 ? 1.0 : -1.0;
        mu = params.material.muFaceplate;
      }
      if (delta > limit) record(1, stepCount + 1, idOf[i], -1 - w, delta / r, params.integration.maxOverlapFraction);
      // Contact point c in the middle of the overlap; lever from the centre L = -l n.
      const double l = r - 0.5 * delta;
      const double cx = x - l * nx, cy = y - l * ny;
      // The drum is one rigid body turning about +z: wall velocity at c is Omega x c.
      const double vwx = -omegaDrum_radps * cy, vwy = omegaDrum_radps * cx;
      const double wx = kin[kStride * i + kOmg], wy = kin[kStride * i + kOmg + 1], wz = kin[kStride * i + kOmg + 2];
      // Particle surface velocity at c: v + w x (-l n).
      const double vrx = kin[kStride * i + kVel] - l * (wy * nz - wz * ny) - vwx;
      const double vry = kin[kStride * i + kVel + 1] - l * (wz * nx - wx * nz) - vwy;
      const double vrz = kin[kStride * i + kVel + 2] - l * (wx * ny - wy * nx);
      const double vn = vrx * nx + vry * ny + vrz * nz;
      double fn = kn * delta - etaN * vn;  // eq. 3, no attraction
      if (fn < 0.0) fn = 0.0;
      const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
      double ftx, fty, ftz;
      contact::tangentialForce<Update>(&wallXi[9 * i + 3 * w], nx, ny, nz, vtx, vty, vtz, kt, etaT,
                                       mu * fn, dt, ftx, fty, ftz);
      if constexpr (Update) mask |= 1u << w;
      fx += fn * nx + ftx;
      fy += fn * ny + fty;
      fz += fn * nz + ftz;
      // eq. 7: T = L x F_t with L = -l n.
      tx -= l * (ny * ftz - nz * fty);
      ty -= l * (nz * ftx - nx * ftz);
      tz -= l * (nx * fty - ny * ftx);
      if constexpr (Record) {
        wallRecord[9 * i + 3 * w] = fn;
        wallRecord[9 * i + 3 * w + 1] = std::sqrt(ftx * ftx + fty * fty + ftz * ftz);
        wallRecord[9 * i + 3 * w + 2] = delta;
      }
    }
    kin[kStride * i + kFrc] = fx;
    kin[kStride * i + kFrc + 1] = fy;
    kin[kStride * i + kFrc + 2] = fz;
    kin[kStride * i + kTrq] = tx;
    kin[kStride * i + kTrq + 1] = ty;
    kin[kStride * i + kTrq + 2] = tz;
    wallMask[i] = mask;
  }

  // Pair forces of the particles of slab s (writes slabs s and s+1), in chunks of particles
  // whose entries fit the thread's buffers, three passes per chunk:
  //  1. distance test over the chunk's half-list entries, branch-free: every entry's inputs go
  //     to the next contact slot and the slot is kept when the spheres touch; the others are
  //     listed for their springs to be cleared;
  //  2. the contact law on the kept slots, structure of arrays, no branch: vectorised;
  //  3. forces, torques and springs written back in the original (i, k) order, so that every
  //     sum is formed in the same order as a plain loop over the list would form it.
  template <bool PerPair, bool Update>
  void pairSlab(int s, PairBuffers& b) {
    if (slabBegin[s] == slabBegin[s + 1]) return;  // also: no particles, kin.data() null
    const double overlapFraction = params.integration.maxOverlapFraction;
    std::int32_t* slotK = b.k.data();
    std::int32_t* slotI = b.i.data();
    std::int32_t* slotJ = b.j.data();
    std::int32_t* clear = b.clear.data();
    std::int32_t* row = b.row.data();
    const std::int32_t* OFF = nbrOffset.data();
    double* H = hist.data();
    ContactLawArgs law;
    law.P = kin.data();
    law.V = kin.data() + kVel;
    law.W = kin.data() + kOmg;
    law.PM = pairMass.data();
    law.H = H;
    law.slotI = slotI;
    law.slotJ = slotJ;
    law.slotK = slotK;
    law.out = b.field(0);
    law.stride = b.capacity;
    law.dt = params.integration.dt_s;
    law.mu = params.material.muParticle;
    law.knFixed = params.contact.kn_Npm;
    law.ktFixed = params.contact.kt_Npm;
    law.ktOverKn = params.contact.ktOverKn;
    law.knPerMass = knPerMass;
    law.etaNPerMass = etaNPerMass;
    law.etaTPerMass = etaTPerMass;
    law.etaNCoef = etaNCoef;
    law.etaTCoef = etaTCoef;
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
      const int m = distancePass(kin.data(), row, nbr.data(), k0, k1, slotK, slotI, slotJ,
                                 clear, nClear, portableDistance);
      if constexpr (Update) {
        for (int q = 0; q < nClear; ++q) H[3 * clear[q]] = H[3 * clear[q] + 1] = H[3 * clear[q] + 2] = 0.0;
      }
      // Pass 2, on whole vectors: the slots past m repeat the first contact (their results are
      // not used), so no scalar remainder loop runs.
      const int mPad = (m + PairBuffers::kPad - 1) & ~(PairBuffers::kPad - 1);
      for (int c = m; c < mPad; ++c) {
        slotK[c] = slotK[0];
        slotI[c] = slotI[0];
        slotJ[c] = slotJ[0];
      }
      if constexpr (PerPair) contactLawPerPair(law, mPad);
      else contactLawFixed(law, mPad);
      // Pass 3: health (rare), then the sums.
      if (anyOverlap(deltaA, minRA, overlapFraction, m)) [[unlikely]] {
        for (int c = 0; c < m; ++c)
          if (deltaA[c] > overlapFraction * minRA[c]) {
            const std::int32_t p = slotI[c], j = slotJ[c];
            record(1, flagStepPair, std::min(idOf[p], idOf[j]), std::max(idOf[p], idOf[j]), deltaA[c] / minRA[c],
                   overlapFraction);
          }
      }
      scatterPass<Update>(b, m, i0, i - i0, kin.data(), H);
    }
  }

  void ensurePairBuffers() {
    if (static_cast<int>(pairBuffers.size()) < threads) pairBuffers.resize(threads);
    for (auto& b : pairBuffers) b.ensure(maxRowEntries);
  }

  // The pair loop over slabs in two colours (see the top of the file); frc/trq hold gravity and
  // the walls already.
  template <bool PerPair, bool Update>
  void pairForces() {
    ensurePairBuffers();
#pragma omp parallel num_threads(threads)
    {
      PairBuffers& buffers = pairBuffers[omp_get_thread_num()];
      for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(dynamic, 1)
        for (int s = colour; s < gridNx; s += 2) pairSlab<PerPair, Update>(s, buffers);
      }
    }
  }

  template <bool PerPair, bool Update, bool Record>
  void computeForcesT() {
    const std::int64_t np = static_cast<std::int64_t>(n());
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    if (Record) wallRecord.resize(9 * n(), 0.0);
#pragma omp parallel for schedule(dynamic, kParticleChunk) num_threads(threads)
    for (std::int64_t i = 0; i < np; ++i) bodyForce<PerPair, Update, Record>(i, R, halfL);
    pairForces<PerPair, Update>();
  }

  // Forces at the current state with the history untouched (the first step, or after restore
  // or a change of gravity).
  void computeInitialForces() {
    if (!listValid) rebuild();
    const bool pp = perPairStiffness;
    if (recordWall) pp ? computeForcesT<true, false, true>() : computeForcesT<false, false, true>();
    else pp ? computeForcesT<true, false, false>() : computeForcesT<false, false, false>();
    forcesValid = true;
  }

  // ---------------------------------------------------------------- integrator

  // Velocity Verlet, one pass per particle and step. The first half kick, the drift and the
  // walls and gravity of the new positions are one piece of per-particle work (advance); the
  // second half kick of a step is done with the next step's advance (the two half kicks of one
  // force, v = (v + a F) + a F, are the same operations as two passes).
  template <bool PerPair, bool Record>
  inline double advance(std::int64_t i, double a, double b, double dt, double R, double halfL) {
    double disp2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      kin[kStride * i + kVel + d] += a * kin[kStride * i + kFrc + d];
      kin[kStride * i + kOmg + d] += b * kin[kStride * i + kTrq + d];
      kin[kStride * i + d] += dt * kin[kStride * i + kVel + d];
      const double u = kin[kStride * i + d] - built[3 * i + d];
      disp2 += u * u;
    }
    bodyForce<PerPair, true, Record>(i, R, halfL);
    return disp2;
  }

  // v += F/m dt/2, w += T/I dt/2 with the forces at the end of the step; health check.
  inline void secondHalfKick(std::int64_t i, double a, double b) {
    double sum = 0.0;
    for (int d = 0; d < 3; ++d) {
      kin[kStride * i + kVel + d] += a * kin[kStride * i + kFrc + d];
      kin[kStride * i + kOmg + d] += b * kin[kStride * i + kTrq + d];
      sum += kin[kStride * i + kVel + d] + kin[kStride * i + kOmg + d] + kin[kStride * i + d];
    }
    if (!std::isfinite(sum)) [[unlikely]] record(3, flagStepPair, idOf[i], -1, sum, 0.0);
  }

  // The first advance of a step() call, over all particles; returns the largest squared
  // displacement since the last rebuild.
  template <bool PerPair, bool Record>
  double advanceAll() {
    const std::int64_t np = static_cast<std::int64_t>(n());
    const double dt = params.integration.dt_s, half = 0.5 * dt;
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    double maxDisp2 = 0.0;
#pragma omp parallel for schedule(dynamic, kParticleChunk) reduction(max : maxDisp2) num_threads(threads)
    for (std::int64_t i = 0; i < np; ++i)
      maxDisp2 = std::max(maxDisp2, advance<PerPair, Record>(i, half * invMass[i], half * invInertia[i], dt, R, halfL));
    return maxDisp2;
  }

  // Slab t's particles once their forces are complete: the second half kick, and with `next`
  // the next step's advance. Returns the largest squared displacement.
  template <bool PerPair, bool Record>
  double finishSlab(int t, bool next) {
    const double dt = params.integration.dt_s, half = 0.5 * dt;
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    double maxDisp2 = 0.0;
    for (std::int64_t i = slabBegin[t]; i < slabBegin[t + 1]; ++i) {
      const double a = half * invMass[i], b = half * invInertia[i];
      secondHalfKick(i, a, b);
      if (next) maxDisp2 = std::max(maxDisp2, advance<PerPair, Record>(i, a, b, dt, R, halfL));
    }
    return maxDisp2;
  }

  // The pair forces of one step as a sweep over the x slabs, each slab finished (finishSlab) as
  // soon as its forces are complete and no pair of the step reads its positions any more:
  // slab t is read and written by pair(t - 1) and pair(t) only. The sums keep the order of the
  // two-colour loop (pairForces): an even slab's own pairs before those of the slab below, an
  // odd slab's below first; so the bits are those of pairForces for any thread count. A slab is
  // loaded from memory once per step and used by its two pair calls and its finish while it is
  // still in the core's cache; the colour loop and a separate particle pass stream every slab
  // three times (on two threads the step is bound by the shared cache's bandwidth).
  //
  // The slabs form segments (sweepBegin: even boundaries, about equal work), two threads each:
  // one claims even slabs upwards from the bottom (pair(e), then the odd pair(e - 1) between
  // its claims and the finishes below), the other downwards from the top; they meet wherever
  // the work runs out, so a thread whose core is slowed does less of the step. The first one
  // out does the odd slab where they met. Between segments: the top odd pair(b - 1) of a
  // segment waits until the next segment has done its first pair(b), and then finishes b.
  template <bool PerPair, bool Record>
  double sweep(bool next) {
    ensurePairBuffers();
    const int nSeg = static_cast<int>(sweepBegin.size()) - 1;
    if (static_cast<int>(segments.size()) < nSeg) segments = std::vector<SweepSegment>(nSeg);
    for (int k = 0; k < nSeg; ++k) {
      segments[k].claims.store(0, std::memory_order_relaxed);
      segments[k].arrived.store(0, std::memory_order_relaxed);
      segments[k].pairsDone[0].store(0, std::memory_order_relaxed);
      segments[k].pairsDone[1].store(0, std::memory_order_relaxed);
    }
    const std::int64_t epoch = ++sweepEpoch;
    const int roles = std::min(threads, 2 * nSeg);
    double maxDisp2 = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : maxDisp2)
    {
      const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
      PairBuffers& buffers = pairBuffers[tid];
      if (nt >= roles) {
        // Role 2k: upwards in segment k, 2k + 1: downwards (the last segment of an odd thread
        // count has the upward role only).
        if (tid < roles) maxDisp2 = sweepRole<PerPair, Record>(tid / 2, tid % 2 == 1, roles, epoch, next, buffers);
      } else if (tid == 0) {  // a smaller team than asked for: every role in turn, top down
        for (int r = roles - 1; r >= 0; --r)
          maxDisp2 = std::max(maxDisp2, sweepRole<PerPair, Record>(r / 2, r % 2 == 1, roles, epoch, next, buffers));
      }
    }
    return maxDisp2;
  }

  template <bool PerPair, bool Record>
  double sweepRole(int k, bool down, int roles, std::int64_t epoch, bool next, PairBuffers& buffers) {
    SweepSegment& seg = segments[k];
    const int a = sweepBegin[k], b = sweepBegin[k + 1], N = gridNx;
    const int evens = (b - a + 1) / 2, topEven = a + 2 * (evens - 1);
    const int rolesHere = std::min(2, roles - 2 * k);  // 1: this role does both ends
    double maxDisp2 = 0.0;
    auto pair = [&](int t) {
      pairSlab<PerPair, true>(t, buffers);
      if (t == a) seg.bottomDone.epoch.store(epoch, std::memory_order_release);
    };
    auto finish = [&](int t) { maxDisp2 = std::max(maxDisp2, finishSlab<PerPair, Record>(t, next)); };
    // The odd slab o below the next segment's bottom b: its pair needs that segment's pair(b).
    auto pairOdd = [&](int o) {
      if (o + 1 == b && b < N) {
        const EpochFlag& f = segments[k + 1].bottomDone;
        spinUntil([&] { return f.epoch.load(std::memory_order_acquire) == epoch; });
      }
      pair(o);
    };
    int mine = 0;
    while (seg.claims.fetch_add(1, std::memory_order_relaxed) < evens) {
      const int e = down ? topEven - 2 * mine : a + 2 * mine;
      ++mine;
      pair(e);
      seg.pairsDone[down].store(mine, std::memory_order_release);
      if (e == 0) finish(0);
      if (!down && e - 1 >= a) {  // below e everything is now done
        pair(e - 1);
        finish(e - 1);
        finish(e);
      } else if (down && e + 1 < b) {  // above e everything is now done
        pairOdd(e + 1);
        finish(e + 1);
        if (e + 2 < N) finish(e + 2);
      }
    }
    if (seg.arrived.fetch_add(1, std::memory_order_acq_rel) == 0) {
      // First out: the odd slab o between the two ends' claims, and the slab above it, as soon
      // as the other end's last even pair (next to o) is done; the other end meanwhile does
      // the rest of its last claim, which touches neither.
      const int theirs = evens - mine;
      if (rolesHere == 2) {
        spinUntil([&] { return seg.pairsDone[!down].load(std::memory_order_acquire) == theirs; });
      }
      const int o = down ? topEven - 2 * mine + 1 : a + 2 * mine - 1;
      if (o >= a && o < b) {
        pairOdd(o);
        finish(o);
        if (o + 1 < N) finish(o + 1);
      }
    }
    return maxDisp2;
  }

  // Slab segments of about equal work (list entries plus particles), one per two threads;
  // boundaries even, every segment but the last at least two slabs.
  void computeSweepRanges() {
    const int N = gridNx;
    const int want = std::max(1, std::min((threads + 1) / 2, N / 2));
    std::vector<double> prefix(N + 1, 0.0);
    for (int t = 0; t < N; ++t)
      prefix[t + 1] = prefix[t] + (nbrOffset[slabBegin[t + 1]] - nbrOffset[slabBegin[t]]) +
                      (slabBegin[t + 1] - slabBegin[t]);
    sweepBegin.assign(1, 0);
    for (int r = 1; r < want; ++r) {
      const int lo = sweepBegin.back() + 2, hi = (N - 2 * (want - r) + 1) & ~1;
      if (lo > hi) break;
      const double target = prefix[N] * r / want;
      int best = lo;
      for (int t = lo; t <= hi; t += 2)
        if (std::abs(prefix[t] - target) < std::abs(prefix[best] - target)) best = t;
      sweepBegin.push_back(best);
    }
    sweepBegin.push_back(N);
  }

  void advanceClock() {
    ++stepCount;
    time_s = static_cast<double>(stepCount) * params.integration.dt_s;
    angle_rad += omegaDrum_radps * params.integration.dt_s;
  }

  // nSteps steps: an advance of all particles, then one sweep per step, each (but the last)
  // with the next step's advance. Stops after a step in which a problem was found (the state
  // is then not whole: some slabs may have advanced into the next step).
  template <bool PerPair, bool Record>
  void runStepsT(std::int64_t nSteps) {
    if (Record) wallRecord.resize(9 * n(), 0.0);
    const double halfSkin = 0.5 * params.integration.skin_m;
    double maxDisp2 = advanceAll<PerPair, Record>();
    advanceClock();
    for (std::int64_t q = 1;; ++q) {
      if (!listValid || maxDisp2 > halfSkin * halfSkin) rebuild();
      const bool next = q < nSteps;
      flagStepPair = stepCount;
      maxDisp2 = sweep<PerPair, Record>(next);
      if (flag.rank != 0 && flag.step <= stepCount) return;
      if (!next) return;
      advanceClock();
    }
  }

  void runSteps(std::int64_t nSteps) {
    if (nSteps <= 0) return;
    if (!forcesValid) {  // history untouched; its problems count for the first step
      flagStepPair = stepCount + 1;
      computeInitialForces();
    }
    const bool pp = perPairStiffness;
    if (recordWall) pp ? runStepsT<true, true>(nSteps) : runStepsT<false, true>(nSteps);
    else pp ? runStepsT<true, false>(nSteps) : runStepsT<false, false>(nSteps);
  }

  Health healthFromFlag() const {
    Health h;
    if (flag.rank == 0) return h;
    h.particleId = flag.id;
    h.step = stepCount;
    const std::int32_t i = indexOf[flag.id];
    std::ostringstream s;
    s.precision(6);
    static const char* wallName[] = {"cylinder", "back faceplate", "front faceplate"};
    if (flag.rank == 3) {
      h.kind = Health::Kind::NonFinite;
      s << "particle " << flag.id << ": non-finite state at step " << stepCount << " (position "
        << kin[kStride * i] << ", " << kin[kStride * i + 1] << ", " << kin[kStride * i + 2] << "; velocity "
        << kin[kStride * i + kVel] << ", " << kin[kStride * i + kVel + 1] << ", " << kin[kStride * i + kVel + 2]
        << "; angular velocity " << kin[kStride * i + kOmg] << ", " << kin[kStride * i + kOmg + 1] << ", " << kin[kStride * i + kOmg + 2]
        << "); reduce integration.dt_s or the stiffness";
    } else if (flag.rank == 2) {
      h.kind = Health::Kind::Escaped;
      s << "particle " << flag.id << " left the drum at step " << stepCount << ": centre at radius "
        << flag.value << " m (drum radius " << params.drum.radius_m << " m), |z| = " << flag.limit
        << " m (faceplates at " << 0.5 * params.drum.length_m << " m)";
    } else {
      h.kind = Health::Kind::Overlap;
      s << "particle " << flag.id << " overlaps ";
      if (flag.otherId >= 0) s << "particle " << flag.otherId;
      else s << "the " << wallName[-1 - flag.otherId];
      s << " by " << flag.value << " of the smaller radius at step " << stepCount
        << " (limit integration.maxOverlapFraction = " << flag.limit
        << "); reduce integration.dt_s or raise the stiffness";
    }
    h.message = s.str();
    return h;
  }

  // ---------------------------------------------------------------- energies

  double kinetic() const {
    double e = 0.0;
    for (std::size_t i = 0; i < n(); ++i) {
      double v2 = 0, w2 = 0;
      for (int d = 0; d < 3; ++d) {
        v2 += kin[kStride * i + kVel + d] * kin[kStride * i + kVel + d];
        w2 += kin[kStride * i + kOmg + d] * kin[kStride * i + kOmg + d];
      }
      e += 0.5 * mass[i] * v2 + 0.5 * w2 / invInertia[i];
    }
    return e;
  }

  // Gravity measured from the lowest point of the drum cavity, plus the springs' energy.
  double potential() const {
    const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
    const double support = std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1]) * R +
                           std::abs(gravity[2]) * halfL;  // max over the cavity of g . p
    double e = 0.0;
    for (std::size_t i = 0; i < n(); ++i) {
      const double gx = gravity[0] * kin[kStride * i] + gravity[1] * kin[kStride * i + 1] + gravity[2] * kin[kStride * i + 2];
      e += mass[i] * (support - gx);
      const double x = kin[kStride * i], y = kin[kStride * i + 1], z = kin[kStride * i + 2], r = kin[kStride * i + 3];
      const double rho = std::sqrt(x * x + y * y);
      const double deltas[3] = {r + rho - R, r - (z + halfL), r - (halfL - z)};
      for (int w = 0; w < kWalls; ++w) {
        if (deltas[w] <= 0.0) continue;
        double kn = params.contact.kn_Npm, kt = params.contact.kt_Npm;
        if (perPairStiffness) {
          kn = knPerMass * mass[i];
          kt = params.contact.ktOverKn * kn;
        }
        const double* xi = &wallXi[9 * i + 3 * w];
        e += 0.5 * kn * deltas[w] * deltas[w] + 0.5 * kt * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
      }
      if (!listValid) continue;
      for (std::int32_t k = nbrOffset[i]; k < nbrOffset[i + 1]; ++k) {
        const std::int32_t j = nbr[k];
        const double dx = x - kin[kStride * j], dy = y - kin[kStride * j + 1], dz = z - kin[kStride * j + 2];
        const double delta = r + kin[kStride * j + 3] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (delta <= 0.0) continue;
        double kn = params.contact.kn_Npm, kt = params.contact.kt_Npm;
        if (perPairStiffness) {
          kn = knPerMass * mass[i] * mass[j] / (mass[i] + mass[j]);
          kt = params.contact.ktOverKn * kn;
        }
        const double* h = &hist[3 * k];
        e += 0.5 * kn * delta * delta + 0.5 * kt * (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      }
    }
    return e;
  }
};

// ------------------------------------------------------------------ checkpoint bytes

namespace {

constexpr char kMagic[8] = {'D', 'S', 'E', 'N', 'G', 'C', 'K', '1'};

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <typename T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  template <typename T, typename A>
  void vec(const std::vector<T, A>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    out_.insert(out_.end(), p, p + sizeof(T) * v.size());
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in) : in_(in) {}
  template <typename T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <typename T, typename A>
  void vec(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (in_.size() - at_) / sizeof(T)) throw std::invalid_argument("checkpoint: truncated");
    v.resize(n);
    if (n) std::memcpy(v.data(), in_.data() + at_, sizeof(T) * n);
    at_ += sizeof(T) * n;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  void need(std::size_t k) {
    if (in_.size() - at_ < k) throw std::invalid_argument("checkpoint: truncated");
  }
  const std::vector<std::uint8_t>& in_;
  std::size_t at_ = 0;
};

// The physics parameters a checkpoint must agree on (everything but threads and rpm).
std::vector<double> physicsFingerprint(const SimParams& p) {
  return {p.drum.radius_m,          p.drum.length_m,          p.big.dMin_m,
          p.big.dMax_m,             p.small.dMin_m,           p.small.dMax_m,
          p.material.density_kgpm3, p.material.restitution,   p.material.muParticle,
          p.material.muCylinder,    p.material.muFaceplate,   p.contact.kn_Npm,
          p.contact.kt_Npm,         p.contact.collisionTime_s, p.contact.ktOverKn,
          p.integration.dt_s,       p.integration.gravity_mps2, p.integration.skin_m,
          p.integration.maxOverlapFraction};
}

// What restore() checks beyond the sizes: a checkpoint is written only from a healthy state,
// so every value is finite, every bead is inside the drum with a radius in (0, R), the ids are
// a permutation and a neighbour list is the one the engine's own rebuild could have made
// (its grid from the radii, slabs covering the particles, each entry a later particle of the
// same or the next slab). A crafted or damaged file that passes the checksum of its container
// then still cannot make the step index outside its arrays.
[[noreturn]] void badCheckpoint(const std::string& why) { throw std::invalid_argument("checkpoint: " + why); }

void requireFinite(const char* what, std::span<const double> v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k])) badCheckpoint(std::string(what) + "[" + std::to_string(k) + "] is not finite");
}

struct RestoredParticles {
  const std::vector<double>& pr;   // x y z r per particle
  const std::vector<double>& vel;  // 3 per particle
  const std::vector<double>& frc;  // 3 per particle
  std::size_t np;
};

// Mass and inertia as addParticle computes them (the same expressions, so the same bits), and a
// next step that keeps the bead within the drum's diameter of where it is: a state that moves a
// bead across the drum in one step could not have been written by a healthy run.
template <typename VM>
void checkDynamics(const RestoredParticles& p, const SimParams& params, const VM& mass, const VM& invMass,
                   const VM& invInertia) {
  const double dt = params.integration.dt_s, reach = 2.0 * params.drum.radius_m;
  for (std::size_t i = 0; i < p.np; ++i) {
    const double r = p.pr[4 * i + 3];
    const double m = params.material.density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (mass[i] != m || invMass[i] != 1.0 / m || invInertia[i] != 1.0 / (0.4 * m * r * r))
      badCheckpoint("particle " + std::to_string(i) + ": mass or inertia does not follow from its radius " + fmt(r) +
                    " m and the density");
    const double* v = &p.vel[3 * i];
    const double* f = &p.frc[3 * i];
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double kick = 0.5 * dt * std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) * invMass[i];
    if (!((speed + kick) * dt <= reach))
      badCheckpoint("particle " + std::to_string(i) + ": speed " + fmt(speed + kick) + " m/s crosses the drum (" +
                    fmt(reach) + " m) in one step of " + fmt(dt) + " s");
  }
}

void checkParticles(const RestoredParticles& p, const SimParams& params, const std::vector<Species>& species,
                    const std::vector<std::int32_t>& idOf) {
  const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
  std::vector<std::uint8_t> seen(p.np, 0);
  for (std::size_t i = 0; i < p.np; ++i) {
    const double x = p.pr[4 * i], y = p.pr[4 * i + 1], z = p.pr[4 * i + 2], r = p.pr[4 * i + 3];
    if (!(r > 0.0) || !(r < R))
      badCheckpoint("particle " + std::to_string(i) + ": radius " + fmt(r) + " m outside (0, " + fmt(R) + ")");
    // The engine's escape test: a healthy state has every centre in the drum.
    if (x * x + y * y > R * R || std::abs(z) > halfL)
      badCheckpoint("particle " + std::to_string(i) + " at (" + fmt(x) + ", " + fmt(y) + ", " + fmt(z) +
                    ") is outside the drum (radius " + fmt(R) + " m, |z| <= " + fmt(halfL) + " m)");
    if (species[i] != Species::Big && species[i] != Species::Small)
      badCheckpoint("particle " + std::to_string(i) + ": species " +
                    std::to_string(static_cast<int>(species[i])) + " is neither 0 (big) nor 1 (small)");
    const std::int32_t id = idOf[i];
    if (id < 0 || static_cast<std::size_t>(id) >= p.np || seen[id]++)
      badCheckpoint("the particle ids are not a permutation of 0.." + std::to_string(p.np - 1) + " (id " +
                    std::to_string(id) + " at index " + std::to_string(i) + ")");
  }
}

// offsets: n + 1 non-decreasing from 0 to entries.
template <typename V>
void checkOffsets(const V& offsets, std::size_t entries) {
  if (offsets.empty() || offsets[0] != 0 || static_cast<std::size_t>(offsets.back()) != entries)
    badCheckpoint("neighbour offsets do not run from 0 to the " + std::to_string(entries) + " entries");
  for (std::size_t k = 1; k < offsets.size(); ++k)
    if (offsets[k] < offsets[k - 1]) badCheckpoint("neighbour offsets decrease at " + std::to_string(k));
}

template <typename VO, typename VN>
void checkList(const RestoredParticles& p, const SimParams& params, int gridNx,
               const std::vector<std::int32_t>& slabBegin, const VO& nbrOffset, const VN& nbr) {
  double rMax = 0.0;
  for (std::size_t i = 0; i < p.np; ++i) rMax = std::max(rMax, p.pr[4 * i + 3]);
  const int grid = std::max(1, static_cast<int>(2.0 * params.drum.radius_m / (2.0 * rMax + params.integration.skin_m)));
  if (gridNx != grid)
    badCheckpoint("neighbour grid of " + std::to_string(gridNx) + " slabs, the radii give " + std::to_string(grid));
  checkOffsets(nbrOffset, nbr.size());
  if (slabBegin.front() != 0 || static_cast<std::size_t>(slabBegin.back()) != p.np)
    badCheckpoint("the slabs do not cover the " + std::to_string(p.np) + " particles");
  for (int s = 0; s < gridNx; ++s)
    if (slabBegin[s + 1] < slabBegin[s]) badCheckpoint("slab " + std::to_string(s + 1) + " begins before slab " + std::to_string(s));
  for (int s = 0; s < gridNx; ++s) {
    // The colouring lets slab s's pairs touch slabs s and s + 1 only.
    const std::int32_t reach = slabBegin[std::min(s + 2, gridNx)];
    for (std::int32_t i = slabBegin[s]; i < slabBegin[s + 1]; ++i)
      for (std::int32_t k = nbrOffset[i]; k < nbrOffset[i + 1]; ++k)
        if (nbr[k] <= i || nbr[k] >= reach)
          badCheckpoint("neighbour entry " + std::to_string(k) + " of particle " + std::to_string(i) + " (slab " +
                        std::to_string(s) + ") names particle " + std::to_string(nbr[k]) + ", outside (" +
                        std::to_string(i) + ", " + std::to_string(reach) + ")");
  }
}

// The list kept across addParticle: the rows of the first n' particles, entries below n'.
template <typename VO, typename VN>
void checkKeptHistory(const VO& nbrOffset, const VN& nbr) {
  checkOffsets(nbrOffset, nbr.size());
  const std::int64_t rows = static_cast<std::int64_t>(nbrOffset.size()) - 1;
  for (std::size_t k = 0; k < nbr.size(); ++k)
    if (nbr[k] < 0 || nbr[k] >= rows)
      badCheckpoint("kept neighbour entry " + std::to_string(k) + " names particle " + std::to_string(nbr[k]) +
                    " of " + std::to_string(rows));
}

}  // namespace

// ------------------------------------------------------------------ Simulation

Simulation::Simulation(const SimParams& params) : impl_(std::make_unique<Impl>(params)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

const SimParams& Simulation::params() const { return impl_->params; }
CollisionPeriods Simulation::collisionPeriods() const { return collisionPeriodsOf(impl_->params); }
int Simulation::threads() const { return impl_->threads; }

std::int64_t Simulation::addParticle(const Eigen::Vector3d& position, double radius_m,
                                     Species species, const Eigen::Vector3d& velocity) {
  Impl& s = *impl_;
  if (!(radius_m > 0.0) || !std::isfinite(radius_m))
    throw ParameterError("particle.radius_m",
                         "value " + fmt(radius_m) + " is outside the allowed range (0, inf)");
  if (2.0 * radius_m >= 2.0 * s.params.drum.radius_m)
    throw ParameterError("particle.radius_m", "value " + fmt(radius_m) +
                                                  " does not fit the drum: allowed (0, " +
                                                  fmt(s.params.drum.radius_m) + ")");
  const double rho = std::hypot(position.x(), position.y());
  if (!position.allFinite() || rho >= s.params.drum.radius_m ||
      std::abs(position.z()) >= 0.5 * s.params.drum.length_m)
    throw ParameterError("particle.position_m",
                         "(" + fmt(position.x()) + ", " + fmt(position.y()) + ", " +
                             fmt(position.z()) + ") is outside the drum (radius " +
                             fmt(s.params.drum.radius_m) + " m, |z| < " +
                             fmt(0.5 * s.params.drum.length_m) + " m)");
  if (!velocity.allFinite()) throw ParameterError("particle.velocity_mps", "non-finite velocity");
  if (s.n() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 16))
    throw std::length_error("too many particles");
  // Keep the springs of the existing contacts: save them by id before the list goes.
  if (s.listValid) {
    s.historyKept = true;
    s.listValid = false;
  }
  const std::int32_t id = static_cast<std::int32_t>(s.n());
  const double m = s.params.material.density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * radius_m *
                   radius_m * radius_m;
  s.kin.insert(s.kin.end(), {position.x(), position.y(), position.z(), radius_m, velocity.x(),
                             velocity.y(), velocity.z(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  s.built.insert(s.built.end(), {position.x(), position.y(), position.z()});
  s.wallXi.insert(s.wallXi.end(), 9, 0.0);
  s.wallMask.push_back(0);
  if (s.recordWall) s.wallRecord.insert(s.wallRecord.end(), 9, 0.0);
  s.mass.push_back(m);
  s.invMass.push_back(1.0 / m);
  s.sqrtMass.push_back(std::sqrt(m));
  s.invInertia.push_back(1.0 / (0.4 * m * radius_m * radius_m));  // I = 2/5 m r^2
  s.species.push_back(species);
  s.idOf.push_back(id);
  s.indexOf.push_back(id);
  s.listValid = false;
  s.forcesValid = false;
  return id;
}

std::size_t Simulation::particleCount() const { return impl_->n(); }
void Simulation::setRpm(double rpm) { impl_->setRpm(rpm); }
double Simulation::drumAngle_rad() const { return impl_->angle_rad; }

Health Simulation::step(std::int64_t nSteps) {
  Impl& s = *impl_;
  s.flag = HealthFlag{};
  s.runSteps(nSteps);
  if (s.flag.rank != 0) return s.healthFromFlag();
  Health h;
  h.step = s.stepCount;
  return h;
}

std::int64_t Simulation::stepCount() const { return impl_->stepCount; }
double Simulation::time_s() const { return impl_->time_s; }
double Simulation::kineticEnergy_J() const { return impl_->kinetic(); }
double Simulation::potentialEnergy_J() const { return impl_->potential(); }

void Simulation::copyState(FrameState& out) const {
  const Impl& s = *impl_;
  const std::size_t np = s.n();
  out.position.resize(np);
  out.velocity.resize(np);
  out.angularVelocity.resize(np);
  out.radius_m.resize(np);
  out.species.resize(np);
  for (std::size_t id = 0; id < np; ++id) {
    const std::size_t i = s.indexOf[id];
    out.position[id] = {s.kin[kStride * i], s.kin[kStride * i + 1], s.kin[kStride * i + 2]};
    out.velocity[id] = {s.kin[kStride * i + kVel], s.kin[kStride * i + kVel + 1], s.kin[kStride * i + kVel + 2]};
    out.angularVelocity[id] = {s.kin[kStride * i + kOmg], s.kin[kStride * i + kOmg + 1], s.kin[kStride * i + kOmg + 2]};
    out.radius_m[id] = s.kin[kStride * i + 3];
    out.species[id] = s.species[i];
  }
}

std::vector<std::uint8_t> Simulation::checkpoint() const {
  const Impl& s = *impl_;
  std::vector<std::uint8_t> out;
  Writer w(out);
  for (char c : kMagic) w.pod(c);
  w.vec(physicsFingerprint(s.params));
  w.pod(s.params.drum.rpm);
  w.pod(s.stepCount);
  w.pod(s.time_s);
  w.pod(s.angle_rad);
  w.pod(s.gravity);
  w.pod(s.rebuilds);
  const std::uint8_t flags = (s.listValid ? 1 : 0) | (s.forcesValid ? 2 : 0) | (s.historyKept ? 4 : 0);
  w.pod(flags);
  // The format keeps the separate arrays of the first engine (x y z r; v; w; F; T).
  w.vec(s.unpack(0, 4));
  w.vec(s.unpack(kVel, 3));
  w.vec(s.unpack(kOmg, 3));
  w.vec(s.unpack(kFrc, 3));
  w.vec(s.unpack(kTrq, 3));
  w.vec(s.mass);
  w.vec(s.invMass);
  w.vec(s.invInertia);
  w.vec(s.species);
  w.vec(s.idOf);
  w.vec(s.built);
  w.vec(s.wallXi);
  w.vec(s.nbrOffset);
  w.vec(s.nbr);
  w.vec(s.hist);
  w.vec(s.slabBegin);
  w.vec(s.cellStart);
  const int grid[3] = {s.gridNx, s.gridNy, s.gridNz};
  w.pod(grid);
  const double cells[3] = {s.cellX, s.cellY, s.cellZ};
  w.pod(cells);
  return out;
}

void Simulation::restore(const std::vector<std::uint8_t>& bytes) {
  Impl& s = *impl_;
  Reader r(bytes);
  char magic[8];
  for (char& c : magic) r.pod(c);
  if (std::memcmp(magic, kMagic, 8) != 0) throw std::invalid_argument("checkpoint: not a drumseg engine checkpoint");
  std::vector<double> fp;
  r.vec(fp);
  const std::vector<double> mine = physicsFingerprint(s.params);
  if (fp.size() != mine.size() || std::memcmp(fp.data(), mine.data(), sizeof(double) * fp.size()) != 0)
    throw std::invalid_argument("checkpoint: written with other physics parameters than this Simulation's");
  Impl t(s.params);
  t.threads = s.threads;
  t.recordWall = s.recordWall;
  double rpm = 0;
  r.pod(rpm);
  t.setRpm(rpm);
  r.pod(t.stepCount);
  r.pod(t.time_s);
  r.pod(t.angle_rad);
  r.pod(t.gravity);
  r.pod(t.rebuilds);
  std::uint8_t flags = 0;
  r.pod(flags);
  t.listValid = flags & 1;
  t.forcesValid = flags & 2;
  t.historyKept = flags & 4;
  std::vector<double> pr, vel, omg, frc, trq;
  r.vec(pr);
  r.vec(vel);
  r.vec(omg);
  r.vec(frc);
  r.vec(trq);
  r.vec(t.mass);
  r.vec(t.invMass);
  r.vec(t.invInertia);
  r.vec(t.species);
  r.vec(t.idOf);
  r.vec(t.built);
  r.vec(t.wallXi);
  r.vec(t.nbrOffset);
  r.vec(t.nbr);
  r.vec(t.hist);
  r.vec(t.slabBegin);
  r.vec(t.cellStart);
  int grid[3];
  r.pod(grid);
  double cells[3];
  r.pod(cells);
  t.gridNx = grid[0];
  t.gridNy = grid[1];
  t.gridNz = grid[2];
  t.cellX = cells[0];
  t.cellY = cells[1];
  t.cellZ = cells[2];
  const std::size_t np = t.mass.size();
  if (!r.done() || pr.size() != 4 * np || vel.size() != 3 * np || omg.size() != 3 * np ||
      frc.size() != 3 * np || trq.size() != 3 * np || t.idOf.size() != np || t.built.size() != 3 * np ||
      t.wallXi.size() != 9 * np || (t.listValid && (t.nbrOffset.size() != np + 1 ||
                                                     t.hist.size() != 3 * t.nbr.size() ||
                                                     static_cast<int>(t.slabBegin.size()) != t.gridNx + 1)) ||
      (t.historyKept && (t.nbrOffset.empty() || t.nbrOffset.size() > np + 1 ||
                         static_cast<std::size_t>(t.nbrOffset.back()) != t.nbr.size() ||
                         t.hist.size() != 3 * t.nbr.size())))
    throw std::invalid_argument("checkpoint: inconsistent sizes");
  if (t.listValid && t.historyKept) badCheckpoint("a valid list and a kept history at once");
  for (const auto& [what, v] : {std::pair<const char*, const std::vector<double>*>{"position/radius", &pr},
                                {"velocity", &vel}, {"angular velocity", &omg}, {"force", &frc}, {"torque", &trq}})
    requireFinite(what, *v);
  requireFinite("mass", t.mass);
  requireFinite("inverse mass", t.invMass);
  requireFinite("inverse inertia", t.invInertia);
  requireFinite("list reference", t.built);
  requireFinite("wall spring", t.wallXi);
  requireFinite("spring", t.hist);
  requireFinite("gravity", t.gravity);
  if (!std::isfinite(t.time_s) || !std::isfinite(t.angle_rad)) badCheckpoint("time or drum angle is not finite");
  // Gravity (tests turn it) kicks every bead each step: the same bound as a bead's speed.
  const double g = std::sqrt(t.gravity[0] * t.gravity[0] + t.gravity[1] * t.gravity[1] + t.gravity[2] * t.gravity[2]);
  const double dt = t.params.integration.dt_s;
  if (!(g * dt * dt <= 2.0 * t.params.drum.radius_m))
    badCheckpoint("gravity of " + fmt(g) + " m/s^2 moves a bead across the drum in one step of " + fmt(dt) + " s");
  const RestoredParticles particles{pr, vel, frc, np};
  checkParticles(particles, t.params, t.species, t.idOf);
  checkDynamics(particles, t.params, t.mass, t.invMass, t.invInertia);
  if (t.listValid) checkList(particles, t.params, t.gridNx, t.slabBegin, t.nbrOffset, t.nbr);
  if (t.historyKept) checkKeptHistory(t.nbrOffset, t.nbr);
  t.kin.assign(kStride * np, 0.0);
  t.pack(pr, 0, 4);
  t.pack(vel, kVel, 3);
  t.pack(omg, kOmg, 3);
  t.pack(frc, kFrc, 3);
  t.pack(trq, kTrq, 3);
  t.wallMask.assign(np, 0);
  for (std::size_t i = 0; i < np; ++i)
    for (int w = 0; w < kWalls; ++w)
      for (int d = 0; d < 3; ++d)
        if (t.wallXi[9 * i + 3 * w + d] != 0.0) t.wallMask[i] |= static_cast<std::uint8_t>(1u << w);
  t.sqrtMass.resize(np);
  for (std::size_t i = 0; i < np; ++i) t.sqrtMass[i] = std::sqrt(t.mass[i]);
  if (t.listValid) t.deriveFromList();
  t.indexOf.assign(np, 0);
  for (std::size_t i = 0; i < np; ++i) t.indexOf.at(t.idOf[i]) = static_cast<std::int32_t>(i);
  if (t.recordWall) t.wallRecord.assign(9 * np, 0.0);
  // Keep the caller's thread count; the slab colouring makes the result independent of it.
  *impl_ = std::move(t);
}

std::size_t Simulation::memoryBytes() const {
  const Impl& s = *impl_;
  // What each array holds from the system, a huge-page array's rounding included.
  auto b = [](const auto& v) {
    using V = std::decay_t<decltype(v)>;
    const std::size_t bytes = v.capacity() * sizeof(typename V::value_type);
    if constexpr (std::is_same_v<typename V::allocator_type, HugePageAllocator<typename V::value_type>>)
      return hugePageReserved(bytes);
    return bytes;
  };
  std::size_t total = b(s.kin) + b(s.mass) +
                      b(s.invMass) + b(s.invInertia) + b(s.sqrtMass) + b(s.pairMass) + b(s.species) + b(s.idOf) + b(s.indexOf) +
                      b(s.built) + b(s.scanPoints) + b(s.wallXi) + b(s.wallMask) + b(s.nbrOffset) + b(s.nbr) + b(s.hist) +
                      b(s.slabBegin) + b(s.cellOf) + b(s.cellStart) + b(s.perm) +
                      b(s.prevOffset) + b(s.prevNbr) + b(s.prevHist) + b(s.slabEntries) +
                      b(s.scratchI) + b(s.wallRecord);
  const auto& sp = s.spares;
  total += b(sp.kin) + b(sp.wallXi) + b(sp.mass) + b(sp.invMass) + b(sp.invInertia) + b(sp.sqrtMass) +
           b(sp.species) + b(sp.idOf) + b(sp.wallMask) + b(sp.wallRecord);
  for (const auto& v : s.slabNbr) total += b(v);
  for (const auto& v : s.slabCount) total += b(v);
  for (const auto& v : s.slabHist) total += b(v);
  return total;
}

// ------------------------------------------------------------------ test access

void SimulationAccess::setGravity(Simulation& sim, const Eigen::Vector3d& g) {
  for (int d = 0; d < 3; ++d) sim.impl_->gravity[d] = g[d];
  sim.impl_->forcesValid = false;
}

std::vector<std::pair<std::int64_t, std::int64_t>> SimulationAccess::neighbourPairs(Simulation& sim) {
  auto& s = *sim.impl_;
  s.rebuild();
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t i = 0; i < s.n(); ++i)
    for (std::int32_t k = s.nbrOffset[i]; k < s.nbrOffset[i + 1]; ++k) {
      const std::int64_t a = s.idOf[i], b = s.idOf[s.nbr[k]];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

void SimulationAccess::recordWallForces(Simulation& sim, bool on) {
  sim.impl_->recordWall = on;
  sim.impl_->wallRecord.assign(on ? 9 * sim.impl_->n() : 0, 0.0);
}

WallContactForce SimulationAccess::lastWallForce(const Simulation& sim, std::int64_t id, Wall wall) {
  const auto& s = *sim.impl_;
  if (!s.recordWall) throw std::logic_error("lastWallForce: recordWallForces is off");
  const double* r = &s.wallRecord[9 * s.indexOf.at(id) + 3 * static_cast<int>(wall)];
  return {r[0], r[1], r[2]};
}

Eigen::Vector3d SimulationAccess::wallSpring(const Simulation& sim, std::int64_t id, Wall wall) {
  const auto& s = *sim.impl_;
  const double* r = &s.wallXi[9 * s.indexOf.at(id) + 3 * static_cast<int>(wall)];
  return {r[0], r[1], r[2]};
}

void SimulationAccess::usePortableDistancePass(Simulation& sim, bool on) { sim.impl_->portableDistance = on; }

std::size_t SimulationAccess::neighbourEntries(const Simulation& sim) { return sim.impl_->nbr.size(); }

std::int64_t SimulationAccess::rebuildCount(const Simulation& sim) { return sim.impl_->rebuilds; }

double SimulationAccess::rebuildSeconds(const Simulation& sim) { return sim.impl_->rebuildSeconds; }

}  // namespace drumseg
