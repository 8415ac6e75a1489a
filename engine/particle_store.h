// The particle store: every per-particle array in the engine's internal order, which the
// neighbour list re-sorts by cell at each rebuild (permute); idOf / indexOf map internal index
// <-> id. The hot data of a particle is one 128-byte record (two cache lines) that the pair
// loop and the integrator read and write; masses, the wall springs and the rebuild's
// references are separate arrays.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/drum_walls.h"
#include "engine/huge_page_allocator.h"
#include "engine/simulation.h"

namespace drumseg {

// Record layout: x y z r | v | w | F | T, 16 doubles (F includes gravity and the walls).
inline constexpr int kStride = 16, kVel = 4, kOmg = 7, kFrc = 10, kTrq = 13;
// The wall force record (tests) per particle: kWalls walls x (normal, tangential, overlap).
inline constexpr int kWallRecordSlots = 3 * kWalls;

struct ParticleStore {
  HugeArray<double> kin;  // records, kStride doubles each
  HugeArray<double> mass, invMass, invInertia;
  std::vector<Species> species;
  std::vector<std::int32_t> idOf;     // internal index -> id
  std::vector<std::int32_t> indexOf;  // id -> internal index
  HugeArray<double> built;            // x, y, z at the last rebuild: the skin test's reference
  HugeArray<double> scanPoints;       // x, y, z, r at the last rebuild: the candidate scan's input
  HugeArray<double> wallXi;           // wall histories (springs), wallSlots() per particle
  HugeArray<std::uint8_t> wallMask;   // bit w: the history of wall w may be non-zero
  bool recordWall = false;            // tests: keep the wall contact forces of every step
  std::vector<double> wallRecord;     // kWallRecordSlots per particle: normal, tangential, overlap
  int historyWidth = 3;               // the contact law's history values per contact (before any add)

  std::size_t n() const { return mass.size(); }
  int wallSlots() const { return kWalls * historyWidth; }
  double* record(std::size_t i) { return kin.data() + kStride * i; }
  const double* record(std::size_t i) const { return kin.data() + kStride * i; }

  // Appends a particle at rest relative to nothing (spring-free), id = n().
  void add(const Eigen::Vector3d& position, double radius_m, Species species, const Eigen::Vector3d& velocity,
           double density_kgpm3);
  // Reorders every per-particle array: new index i holds old particle perm[i]. Also takes the
  // rebuild's references (built, scanPoints) from the new positions.
  void permute(const std::vector<std::int32_t>& perm, int threads);
  void recordWallForces(bool on);

  // One field of the records as a plain array (the checkpoint format), and back.
  std::vector<double> unpack(int offset, int width) const;
  void pack(const std::vector<double>& in, int offset, int width);

  std::size_t memoryBytes() const;

 private:
  // The permutation's second copy of every array: it permutes into these and swaps.
  struct Spares {
    HugeArray<double> kin, wallXi, mass, invMass, invInertia;
    std::vector<Species> species;
    std::vector<std::int32_t> idOf;
    HugeArray<std::uint8_t> wallMask;
    std::vector<double> wallRecord;
  } spares_;
};

// What an array holds from the system, a huge-page array's rounding included.
template <class V>
std::size_t arrayBytes(const V& v) {
  const std::size_t bytes = v.capacity() * sizeof(typename V::value_type);
  if constexpr (std::is_same_v<typename V::allocator_type, HugePageAllocator<typename V::value_type>>)
    return hugePageReserved(bytes);
  return bytes;
}

}  // namespace drumseg
