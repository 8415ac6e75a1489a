// Small scenes for the engine tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg::testing {

// A drum at rest, one thread, paper materials, the given step.
inline SimParams testParams(double radius_m = 0.05, double length_m = 0.01, double dt_s = 2e-5) {
  SimParams p;
  p.drum.radius_m = radius_m;
  p.drum.length_m = length_m;
  p.integration.dt_s = dt_s;
  p.integration.threads = 1;
  return p;
}

inline double sphereMass(const SimParams& p, double r) {
  return p.material.density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

inline FrameState stateOf(const Simulation& sim) {
  FrameState s;
  sim.copyState(s);
  return s;
}

}  // namespace drumseg::testing
