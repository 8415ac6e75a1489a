// Small scenes for the engine tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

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

// Every position, velocity, spin and radius the same to the bit.
inline bool sameBits(const FrameState& a, const FrameState& b) {
  auto eq = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(x[0]) * x.size()) == 0;
  };
  return eq(a.position, b.position) && eq(a.velocity, b.velocity) && eq(a.angularVelocity, b.angularVelocity) &&
         eq(a.radius_m, b.radius_m);
}

// Drops `count` beads at random positions without overlap: x, y within +-halfWidth_m and inside
// the cylinder, z clear of the plates; bead k gets radius radiusOf(k) (Big above 0.5 mm) and,
// with speed_mps > 0, a velocity with random components in [-speed_mps, speed_mps].
template <typename RadiusOf>
void dropBeads(Simulation& sim, std::uint64_t seed, std::size_t count, double halfWidth_m,
               RadiusOf radiusOf, double speed_mps = 0.0) {
  const double R = sim.params().drum.radius_m, halfL = 0.5 * sim.params().drum.length_m;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> placed;
  std::vector<double> radii;
  while (placed.size() < count) {
    const double r = radiusOf(placed.size());
    const Eigen::Vector3d x(u(rng) * halfWidth_m, u(rng) * halfWidth_m, u(rng) * (halfL - r - 1e-5));
    if (std::hypot(x.x(), x.y()) > R - r - 1e-5) continue;
    bool ok = true;
    for (std::size_t k = 0; k < placed.size() && ok; ++k) ok = (placed[k] - x).norm() > r + radii[k];
    if (!ok) continue;
    placed.push_back(x);
    radii.push_back(r);
    const Species species = r > 0.5e-3 ? Species::Big : Species::Small;
    if (speed_mps > 0.0) sim.addParticle(x, r, species, Eigen::Vector3d(u(rng), u(rng), u(rng)) * speed_mps);
    else sim.addParticle(x, r, species);
  }
}

}  // namespace drumseg::testing
