// The neighbour list's rebuild: grid, cell sort, candidate scan per slab, springs carried over.
#include "engine/neighbour_list.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace drumseg {

void NeighbourList::rebuild(ParticleStore& store, const SimParams& params, int threads) {
  const std::size_t np = store.n();
  // The old list (in the old order) is where the springs are found again.
  std::int32_t prevN = 0;
  if (valid || historyKept) {
    prevOffset_.swap(offset);
    prevNbr_.swap(nbr);
    prevHist_.swap(hist);
    prevN = static_cast<std::int32_t>(prevOffset_.size()) - 1;
  }
  ++rebuilds;

  // Grid over the drum's bounding box: cells at least one cutoff wide in x and y (an x slab
  // of cells is the unit of the thread colouring) and half a cutoff in z, where the drum is
  // thin and a z column of cells is one contiguous index range.
  const double* kin = store.kin.data();  // the old order, until the permutation below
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
  cellOf_.resize(np);
  cellStart.assign(nCells + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < npi; ++i) {
    const int ix = cellIndex((kin[kStride * i] + R) / cellX, gridNx);
    const int iy = cellIndex((kin[kStride * i + 1] + R) / cellY, gridNy);
    const int iz = cellIndex((kin[kStride * i + 2] + 0.5 * L) / cellZ, gridNz);
    cellOf_[i] = (ix * gridNy + iy) * gridNz + iz;
  }
  for (std::size_t i = 0; i < np; ++i) ++cellStart[cellOf_[i] + 1];
  for (int c = 0; c < nCells; ++c) cellStart[c + 1] += cellStart[c];
  perm_.resize(np);
  scratch_.assign(cellStart.begin(), cellStart.end() - 1);
  for (std::size_t i = 0; i < np; ++i) perm_[scratch_[cellOf_[i]]++] = static_cast<std::int32_t>(i);

  // Every per-particle array in one pass.
  store.permute(perm_, threads);

  // Half list per x slab, in parallel; springs found again in the old list.
  const int slabCells = gridNy * gridNz;
  slabBegin.resize(gridNx + 1);
  for (int s = 0; s <= gridNx; ++s) slabBegin[s] = cellStart[s * slabCells];
  slabNbr_.resize(gridNx);
  slabCount_.resize(gridNx);
  slabHist_.resize(gridNx);
  slabEntries_.assign(gridNx, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int s = 0; s < gridNx; ++s) {
    buildSlab(s, store, params, rMax);
    findSprings(s, prevN);
  }

  offset.resize(np + 1);
  offset[0] = 0;
  std::size_t total = 0;
  for (int s = 0; s < gridNx; ++s) {
    for (std::size_t q = 0; q < slabCount_[s].size(); ++q) {
      total += slabCount_[s][q];
      offset[slabBegin[s] + q + 1] = static_cast<std::int32_t>(total);
    }
  }
  if (total > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::runtime_error("neighbour list exceeds 2^31 entries");
  nbr.resize(total);
  hist.resize(static_cast<std::size_t>(width) * total);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int s = 0; s < gridNx; ++s) {
    const std::size_t at = offset[slabBegin[s]];
    std::copy(slabNbr_[s].begin(), slabNbr_[s].begin() + slabEntries_[s], nbr.begin() + at);
    std::copy(slabHist_[s].begin(), slabHist_[s].begin() + width * slabEntries_[s], hist.begin() + width * at);
  }
  valid = true;
  historyKept = false;
  measureRows();
}

// The half list of slab s. A forward cell is scanned only if its box comes nearer to i than
// r_i + r_max + skin (a small bead reaches few of the 13 cells sized for two big ones). The
// boundary used is always the one i's cell shares with that cell, so a particle clamped into
// an edge cell lies beyond it; the margin covers the rounding of the cell assignment.
// Candidates are read from the compact `scanPoints` and appended without a branch (the slot is
// kept when they are in range), so slabNbr has slack beyond slabEntries_[s].
void NeighbourList::buildSlab(int s, const ParticleStore& store, const SimParams& params, double rMax) {
  const double skin = params.integration.skin_m;
  const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
  const double margin = 1e-9 * (R + halfL);
  auto& out = slabNbr_[s];
  auto& cnt = slabCount_[s];
  cnt.assign(slabBegin[s + 1] - slabBegin[s], 0);
  const double* __restrict X = store.scanPoints.data();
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
  slabEntries_[s] = static_cast<std::int32_t>(used);
}

// The springs of slab s's new entries, from the old list: a pair (a, b) in the new order was
// (perm_[a], perm_[b]) before, stored once in the row of the lower old index as the spring of
// that particle relative to the other. Particles barely move between rebuilds, so the old
// rows are visited almost in order. Old indices >= prevN are particles added since.
void NeighbourList::findSprings(int s, std::int32_t prevN) {
  auto& hs = slabHist_[s];
  const std::size_t used = static_cast<std::size_t>(slabEntries_[s]), w = static_cast<std::size_t>(width);
  if (hs.size() < w * used) hs.resize(std::max(2 * hs.size(), w * used));
  const std::int32_t* nb = slabNbr_[s].data();
  const std::int32_t* cnt = slabCount_[s].data();
  std::size_t q = 0;
  for (std::int32_t i = slabBegin[s]; i < slabBegin[s + 1]; ++i) {
    const std::int32_t oi = perm_[i];
    for (std::int32_t e = 0; e < cnt[i - slabBegin[s]]; ++e, ++q) {
      const std::int32_t oj = perm_[nb[q]];
      const std::int32_t lo = std::min(oi, oj), hi = std::max(oi, oj);
      double* h = &hs[w * q];
      std::fill_n(h, w, 0.0);
      if (hi >= prevN) continue;
      for (std::int32_t m = prevOffset_[lo]; m < prevOffset_[lo + 1]; ++m) {
        if (prevNbr_[m] != hi) continue;
        const double* v = &prevHist_[w * m];
        // A zero history stays +0 (no -0 from a sign), as a fresh contact's.
        if (std::any_of(v, v + w, [](double x) { return x != 0.0; })) {
          const bool turned = oi != lo;
          for (std::size_t d = 0; d < w; ++d) h[d] = turned ? swapSign[d] * v[d] : 1.0 * v[d];
        }
        break;
      }
    }
  }
}

void NeighbourList::measureRows() {
  maxRowEntries = 0;
  for (std::size_t i = 0; i + 1 < offset.size(); ++i) maxRowEntries = std::max(maxRowEntries, offset[i + 1] - offset[i]);
}

std::size_t NeighbourList::memoryBytes() const {
  std::size_t total = arrayBytes(offset) + arrayBytes(nbr) + arrayBytes(hist) + arrayBytes(pairTerm) +
                      arrayBytes(slabBegin) + arrayBytes(cellStart) + arrayBytes(cellOf_) + arrayBytes(perm_) +
                      arrayBytes(scratch_) + arrayBytes(prevOffset_) + arrayBytes(prevNbr_) + arrayBytes(prevHist_) +
                      arrayBytes(slabEntries_);
  for (const auto& v : slabNbr_) total += arrayBytes(v);
  for (const auto& v : slabCount_) total += arrayBytes(v);
  for (const auto& v : slabHist_) total += arrayBytes(v);
  return total;
}

}  // namespace drumseg
