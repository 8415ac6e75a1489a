// Test and benchmark access to engine internals that the study layer has no business with:
// gravity direction, the neighbour list as id pairs, the last wall contact forces.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/simulation.h"

namespace drumseg {

enum class Wall : int { Cylinder = 0, Back = 1, Front = 2 };

// Normal and tangential force magnitudes (N) of one particle-wall contact in the last step.
struct WallContactForce {
  double normal_N = 0;
  double tangential_N = 0;
  double overlap_m = 0;
};

class SimulationAccess {
 public:
  // Gravity as a vector (m/s^2); params() keep their -y convention for the study.
  static void setGravity(Simulation& sim, const Eigen::Vector3d& g_mps2);
  // The spin of particle `id` (rad/s); the forces are recomputed at the next step.
  static void setAngularVelocity(Simulation& sim, std::int64_t id, const Eigen::Vector3d& w_radps);
  // Rebuilds the neighbour list now and returns it as (lower id, higher id) pairs, sorted.
  static std::vector<std::pair<std::int64_t, std::int64_t>> neighbourPairs(Simulation& sim);
  // Records the wall contact forces of every step (off by default: a second instantiation of
  // the wall kernel, no branch per contact).
  static void recordWallForces(Simulation& sim, bool on);
  static WallContactForce lastWallForce(const Simulation& sim, std::int64_t id, Wall wall);
  // Tangential spring of a particle-wall contact (m), in the lab frame.
  static Eigen::Vector3d wallSpring(const Simulation& sim, std::int64_t id, Wall wall);
  // The scalar distance pass of the pair loop even where the AVX-512 one would run (the
  // portable path's test; both give the same bits).
  static void usePortableDistancePass(Simulation& sim, bool on);
  // Entries of the half neighbour list (pairs within r_i + r_j + skin).
  static std::size_t neighbourEntries(const Simulation& sim);
  // Number of neighbour-list rebuilds so far, and the wall time they took (s).
  static std::int64_t rebuildCount(const Simulation& sim);
  static double rebuildSeconds(const Simulation& sim);
};

}  // namespace drumseg
