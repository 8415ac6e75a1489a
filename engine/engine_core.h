// The parts a Simulation is composed of, in one place for the kernels: the particle store, the
// neighbour list, the walls, the sweep and its per-thread buffers, health, the clock. The
// contact law's kernels (law_engine.h) work on it; it knows no contact law.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/drum_walls.h"
#include "engine/health.h"
#include "engine/neighbour_list.h"
#include "engine/pair_buffers.h"
#include "engine/params.h"
#include "engine/particle_store.h"
#include "engine/sweep.h"

namespace drumseg {

class ContactModel;

struct EngineCore {
  SimParams params;
  int threads = 1;
  double gravity[3] = {0, 0, 0};  // m/s^2
  double omegaDrum_radps = 0;
  ParticleStore store;
  NeighbourList list;
  DrumWalls walls;
  Sweep sweep;
  std::vector<PairBuffers> pairBuffers;  // per thread
  HealthLog health;
  bool forcesValid = false;       // the records' forces are those of the current state
  bool portableDistance = false;  // tests: the scalar distance pass even where AVX-512 is there
  std::int64_t stepCount = 0;
  double time_s = 0;
  double angle_rad = 0;

  explicit EngineCore(const SimParams& p);  // p validated by the caller
  std::size_t n() const { return store.n(); }
  void setRpm(double rpm);  // throws ParameterError("drum.rpm")
  // The contact law's history layout (ContactLawEntry::historySwap), before any particle.
  void setHistory(std::span<const double> swapSigns) {
    list.setHistory(swapSigns);
    store.historyWidth = list.width;
  }
  void advanceClock();
  void ensurePairBuffers();
  // Rebuilds the neighbour list (timed) and derives what depends on it: the law's per-entry
  // terms, the sweep's plan.
  void rebuildList(const ContactModel& model);
  // The same derivations for a list read from a checkpoint.
  void listRestored(const ContactModel& model);
  double kineticEnergy() const;
  // Gravity measured from the lowest point of the drum cavity (J).
  double gravityEnergy() const;
};

}  // namespace drumseg
