// Per-thread scratch of the pair kernel (pair_kernel.h): one slot per contact of a chunk,
// structure of arrays (the contact's entry and particles, the contact law's outputs: force,
// torques, overlap, and its history values after the fixed fields). Sized once; it only grows
// when a rebuild finds a particle with more list entries than before, or a law keeps more
// history.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace drumseg {

struct PairBuffers {
  enum Field { Fx, Fy, Fz, Tix, Tiy, Tiz, Tjx, Tjy, Tjz, Delta, MinR, kFixedFields };
  // History value d of a slot is field history(d).
  static constexpr int history(int d) { return kFixedFields + d; }
  static constexpr int kChunk = 256;  // entries per chunk (plus one particle's): ~L1 size
  static constexpr int kPad = 8;      // the contact law runs on multiples of 8 slots (AVX-512)
  std::size_t capacity = 0;           // slots per field
  int historyWidth = 0;
  std::vector<double> data;
  std::vector<std::int32_t> k, i, j, clear;
  std::vector<std::int32_t> row;  // the particle of each entry of the chunk
  std::vector<double> acc;        // 6 per particle of a chunk: its own force and torque sums

  void ensure(int maxRowEntries, int width) {
    const std::size_t want = kChunk + static_cast<std::size_t>(maxRowEntries) + kPad;
    if (want <= capacity && width <= historyWidth) return;
    capacity = std::max(capacity, (want + 7) & ~std::size_t{7});
    historyWidth = std::max(historyWidth, width);
    data.assign(capacity * (kFixedFields + historyWidth), 0.0);
    k.assign(capacity, 0);
    i.assign(capacity, 0);
    j.assign(capacity, 0);
    clear.assign(capacity, 0);
    row.assign(capacity + kPad, 0);
    acc.assign(6 * static_cast<std::size_t>(kChunk), 0.0);
  }
  double* field(int q) { return data.data() + q * capacity; }
  const double* field(int q) const { return data.data() + q * capacity; }
};

}  // namespace drumseg
