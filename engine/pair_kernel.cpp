// The law-free passes of the pair kernel: the distance test (scalar and AVX-512) and the
// write-back of forces, torques and springs.
#include "engine/pair_kernel.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace drumseg {
namespace {

// The partner's record is prefetched this many list entries ahead (slab s + 1 is not in cache).
constexpr int kPrefetchAhead = 16;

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

}  // namespace

// row[0..k1-k0) holds the particle of entries k0..k1-1.
int distancePass(const double* __restrict P, const std::int32_t* __restrict row,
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

namespace {

// Pass 3: forces and torques back to the particles, history (springs) back to the list. Particle i's own
// sums run over its contacts in list order, starting from zero, and are added to its record
// after the chunk; j's share is subtracted in list order. Segmented sums without a branch:
// `acc` restarts at each new i and its running value is stored for i (the last store wins).
// Since j > i for every entry, this is the order of the plain loop
//   for i: { for k: { fi += f; F[j] -= f; }  F[i] += fi; }

// Width: the history values per slot, a constant for the laws' usual widths (0, 3, 6), else
// -1 and the run-time `width`.
template <bool Update, int Width>
void scatterOut(const std::int32_t* __restrict slotI, const std::int32_t* __restrict slotJ,
                       const std::int32_t* __restrict slotK, const double* __restrict out,
                       std::size_t stride, double* __restrict acc, int m, std::int32_t i0, int nParticles,
                       double* __restrict K, double* __restrict H, int width) {
  const double* __restrict fx = out + PairBuffers::Fx * stride;
  const double* __restrict fy = out + PairBuffers::Fy * stride;
  const double* __restrict fz = out + PairBuffers::Fz * stride;
  const double* __restrict tix = out + PairBuffers::Tix * stride;
  const double* __restrict tiy = out + PairBuffers::Tiy * stride;
  const double* __restrict tiz = out + PairBuffers::Tiz * stride;
  const double* __restrict tjx = out + PairBuffers::Tjx * stride;
  const double* __restrict tjy = out + PairBuffers::Tjy * stride;
  const double* __restrict tjz = out + PairBuffers::Tjz * stride;
  const double* __restrict h = out + PairBuffers::history(0) * stride;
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
      const int w = Width >= 0 ? Width : width;
      for (int d = 0; d < w; ++d) H[w * k + d] = h[d * stride + c];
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

}  // namespace

template <bool Update>
void scatterPass(PairBuffers& b, int m, std::int32_t i0, int nParticles, double* K, double* H, int width) {
  auto run = [&]<int Width>() {
    scatterOut<Update, Width>(b.i.data(), b.j.data(), b.k.data(), b.field(0), b.capacity, b.acc.data(), m, i0,
                              nParticles, K, H, width);
  };
  switch (width) {
    case 0: return run.template operator()<0>();
    case 3: return run.template operator()<3>();
    case 6: return run.template operator()<6>();
    default: return run.template operator()<-1>();
  }
}

template void scatterPass<true>(PairBuffers&, int, std::int32_t, int, double*, double*, int);
template void scatterPass<false>(PairBuffers&, int, std::int32_t, int, double*, double*, int);

}  // namespace drumseg
