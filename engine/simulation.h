// The public face of the DEM engine: a drum full of spheres that steps in time.
// The contract the study layer codes against; implementation details stay in engine/*.cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/params.h"

namespace drumseg {

enum class Species : std::uint8_t { Big = 0, Small = 1 };

// State of every particle, ordered by particle id (0..n-1), whatever order the engine keeps
// internally. Positions in m, velocities in m/s, angular velocities in rad/s.
struct FrameState {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Vector3d> velocity;
  std::vector<Eigen::Vector3d> angularVelocity;
  std::vector<double> radius_m;
  std::vector<Species> species;
  std::size_t size() const { return radius_m.size(); }
};

// Per-step health: the step loop stops at the first problem and says which particle and what.
struct Health {
  enum class Kind { Ok, NonFinite, Escaped, Overlap };
  Kind kind = Kind::Ok;
  std::int64_t particleId = -1;
  std::int64_t step = -1;
  std::string message;  // human-readable, names the particle, the value and the limit
  bool ok() const { return kind == Kind::Ok; }
};

// Normal and tangential collision periods (s) of every pair type; the time step must not
// exceed a tenth of the smallest (Ting & Corkum).
struct CollisionPeriods {
  double bigBigNormal_s, bigBigTangential_s;
  double smallSmallNormal_s, smallSmallTangential_s;
  double bigSmallNormal_s, bigSmallTangential_s;
  double bigWallNormal_s, bigWallTangential_s;
  double smallWallNormal_s, smallWallTangential_s;
  // The shortest half-period of a rolling spring (a law with epsd2 rolling), else infinite.
  double rollingSpring_s = std::numeric_limits<double>::infinity();
  double smallest_s() const;
};

// The periods for `params` (lightest bead of each species, the shortest): the same numbers
// Simulation::collisionPeriods() gives, without building a Simulation.
CollisionPeriods collisionPeriodsOf(const SimParams& params);

struct FillReport {
  int nBig = 0, nSmall = 0;
  double fillFraction = 0;      // achieved: area under the levelled surface / drum cross-section
  double packingFraction = 0;   // achieved: solid volume / bed volume under the surface
  double settleTime_s = 0;      // simulated time spent settling
  double finalKineticEnergy_J = 0;  // mean per particle at the end
};

class Simulation {
 public:
  // Validates params (throws ParameterError); an empty drum.
  explicit Simulation(const SimParams& params);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  const SimParams& params() const;
  CollisionPeriods collisionPeriods() const;

  // Adds a particle, returns its id (ids are dense, in insertion order).
  std::int64_t addParticle(const Eigen::Vector3d& position, double radius_m, Species species,
                           const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  std::size_t particleCount() const;

  // Drum speed can change between steps (rotation starts after settling).
  void setRpm(double rpm);
  double drumAngle_rad() const;  // accumulated rotation angle about +z

  // Advances nSteps steps of dt (or fewer if health fails; the state is then the last good one
  // only if the caller restores a checkpoint). Returns the health after the last step taken.
  Health step(std::int64_t nSteps);

  std::int64_t stepCount() const;
  double time_s() const;
  double kineticEnergy_J() const;   // translational + rotational
  double potentialEnergy_J() const; // gravitational + elastic (normal and tangential springs)

  // Fills `out` in id order.
  void copyState(FrameState& out) const;

  // Whole state, contact history included, as bytes; restore() into a Simulation built with
  // the same params gives bitwise the same continuation (same thread count).
  std::vector<std::uint8_t> checkpoint() const;
  void restore(const std::vector<std::uint8_t>& bytes);

  // Bytes held by the engine's arrays (capacities), for the memory report.
  std::size_t memoryBytes() const;
  // OpenMP threads the step loop uses (params().integration.threads resolved).
  int threads() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend class SimulationAccess;  // tests
};

// Builds the initial bed in `sim` (which must be empty, drum at rest): inserts the computed
// numbers of beads, settles, levels the surface, settles again. Same seed -> same bed.
// `progress` (may be empty) is called now and then with a line of text.
FillReport fillDrum(Simulation& sim, const FillParams& fill,
                    const std::function<void(const std::string&)>& progress = {});

// Number of big and small beads that fill the drum to `fill` (solid volume from fill fraction,
// drum volume and packing fraction, split by the volume ratio, over the mean bead volume).
std::pair<int, int> beadCounts(const SimParams& params, const FillParams& fill);

}  // namespace drumseg
