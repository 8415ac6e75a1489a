// The neighbour list: cells over the drum, a Verlet skin, the rebuild that re-sorts the
// particles by cell, and the tangential springs carried across rebuilds.
//
// Cells are at least one cutoff (2 r_max + skin) wide in x and y (an x slab of cells is the
// unit of the threads' work, see sweep.h) and half that in z, stored z fastest. The list is a
// flat half list (CSR: offset per particle, neighbour indices), every pair once with j > i,
// within r_i + r_j + skin, so it reaches from a slab only into the same or the next one. The
// contact law's history lives beside it (`width` doubles per entry, as the law declares: the
// tangential spring of i relative to j, a rolling spring, ...) and is found again at a rebuild
// in the old list by the pair's old indices, each value multiplied by its `swapSign` when the
// pair's order turned.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/huge_page_allocator.h"
#include "engine/particle_store.h"
#include "engine/params.h"

namespace drumseg {

struct NeighbourList {
  HugeArray<std::int32_t> offset;  // n + 1
  HugeArray<std::int32_t> nbr;
  HugeArray<double> hist;          // width per entry
  HugeArray<double> pairTerm;      // per entry: the contact law's constant (ContactLaw::pairTerm)
  std::vector<std::int32_t> slabBegin;  // particle index range of each x slab
  std::vector<std::int32_t> cellStart;  // particle index range of each cell
  int gridNx = 1, gridNy = 1, gridNz = 1;
  double cellX = 1, cellY = 1, cellZ = 1;
  int maxRowEntries = 0;  // most entries of one particle
  int width = 3;                            // history values per entry (ContactLaw::kHistoryWidth)
  std::vector<double> swapSign{-1, -1, -1};  // per value: its factor when i and j swap
  bool valid = false;
  // addParticle appends particles, so the list of the particles before it stays valid for
  // finding their springs again at the next rebuild (valid is false meanwhile).
  bool historyKept = false;
  std::int64_t rebuilds = 0;
  double rebuildSeconds = 0;  // wall time of the rebuilds (EngineCore::rebuildList), for the benchmark

  int slabs() const { return gridNx; }
  // The law's history layout; before any entry exists.
  void setHistory(std::span<const double> signs) {
    width = static_cast<int>(signs.size());
    swapSign.assign(signs.begin(), signs.end());
  }
  // Re-sorts `store` by cell and builds the list; the springs of continuing contacts are
  // carried over. pairTerm is left to the contact law (ContactModel::listChanged).
  void rebuild(ParticleStore& store, const SimParams& params, int threads);
  // maxRowEntries from the offsets (after a rebuild or a restore).
  void measureRows();
  std::size_t memoryBytes() const;

 private:
  void buildSlab(int s, const ParticleStore& store, const SimParams& params, double rMax);
  void findSprings(int s, std::int32_t prevN);

  // Scratch reused across rebuilds (no allocation in the steady state).
  std::vector<std::int32_t> cellOf_, perm_, scratch_;
  HugeArray<std::int32_t> prevOffset_, prevNbr_;  // the list before the rebuild, old indices
  HugeArray<double> prevHist_;
  std::vector<std::vector<std::int32_t>> slabNbr_, slabCount_;
  std::vector<std::vector<double>> slabHist_;
  std::vector<std::int32_t> slabEntries_;  // entries found in each slab (slabNbr_ has slack)
};

// Cell of a coordinate u in cell widths, clamped to [0, n): clamped before the conversion, as
// converting a double outside int's range (a bead blown to 1e287 m before the health check
// stops the run, found by fuzz_checkpoint) is undefined. Values in range convert as before.
inline int cellIndex(double u, int n) {
  if (!(u >= 0.0)) return 0;  // NaN too
  if (u >= static_cast<double>(n)) return n - 1;
  return static_cast<int>(u);
}

}  // namespace drumseg
