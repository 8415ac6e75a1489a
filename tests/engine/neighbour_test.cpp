// Cell-list neighbours against brute force; tangential springs carried across rebuilds.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "engine/neighbour_list.h"
#include "engine/particle_store.h"
#include "engine/simulation.h"
#include "engine/simulation_access.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::stateOf;
using testing::testParams;

TEST(NeighbourList, CellListEqualsBruteForceOnRandomPolydisperseSets) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SimParams p = testParams(0.012, 0.008);
    p.integration.skin_m = seed == 3 ? 1e-3 : 2e-4;
    Simulation sim(p);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), rad(0.2e-3, 1.0e-3);
    while (sim.particleCount() < 3000) {
      const double r = rad(rng);
      const Eigen::Vector3d x(u(rng) * 0.012, u(rng) * 0.012, u(rng) * 0.004);
      if (std::hypot(x.x(), x.y()) >= 0.012) continue;
      sim.addParticle(x, r, Species::Small);
    }
    const auto pairs = SimulationAccess::neighbourPairs(sim);
    const FrameState s = stateOf(sim);
    std::vector<std::pair<std::int64_t, std::int64_t>> brute;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        const double rc = s.radius_m[i] + s.radius_m[j] + p.integration.skin_m;
        if ((s.position[i] - s.position[j]).squaredNorm() < rc * rc) brute.emplace_back(i, j);
      }
    EXPECT_GT(brute.size(), 1000u);
    EXPECT_EQ(pairs, brute) << "seed " << seed;
  }
}

// Two spheres in a sticking contact build a tangential spring; a rebuild (re-sort) and an
// added particle keep it, by id pair.
TEST(NeighbourList, SpringSurvivesRebuildsAndAddedParticles) {
  SimParams p = testParams();
  p.integration.gravity_mps2 = 0.0;
  Simulation sim(p);
  const double r = 1e-3;
  sim.addParticle({0.01, 0, 0}, r, Species::Big, {0, 0.05, 0});
  sim.addParticle({0.01 - 2 * r + 2e-5, 0, 0}, r, Species::Big, {0, -0.05, 0});
  ASSERT_TRUE(sim.step(5).ok());
  const double before = sim.potentialEnergy_J();
  const double normalOnly = 0.5 * p.contact.kn_Npm * std::pow(2 * r - (stateOf(sim).position[0] - stateOf(sim).position[1]).norm(), 2);
  EXPECT_GT(before - normalOnly, 1e-3 * before);  // a tangential spring is stored
  SimulationAccess::neighbourPairs(sim);          // rebuild, re-sort
  EXPECT_EQ(sim.potentialEnergy_J(), before);
  sim.addParticle({-0.02, 0, 0}, r, Species::Big);  // drops the list, keeps the springs by id
  SimulationAccess::neighbourPairs(sim);
  EXPECT_EQ(sim.potentialEnergy_J(), before);
}

// A history of mixed layout (3 values that flip when i and j swap, a tangential spring, and 3
// that keep their sign, a rolling spring) carried across a rebuild in which the pair's order
// turns: particle 0 sits in the x slab below particle 1, then they trade places.
TEST(NeighbourList, HistoryCarriedAcrossARebuildTakesEachValuesSwapSign) {
  SimParams p = testParams();
  ParticleStore store;
  NeighbourList list;
  const std::array<double, 6> signs = {-1, -1, -1, 1, 1, 1};
  list.setHistory(signs);
  store.historyWidth = list.width;
  const double r = 1e-3, cellX = 2.0 * p.drum.radius_m / static_cast<int>(2.0 * p.drum.radius_m / (2 * r + p.integration.skin_m));
  const double boundary = -p.drum.radius_m + 20 * cellX;
  store.add({boundary - 0.7e-3, 0, 0}, r, Species::Big, {0, 0, 0}, p.material.density_kgpm3);
  store.add({boundary + 0.7e-3, 0, 0}, r, Species::Big, {0, 0, 0}, p.material.density_kgpm3);
  list.rebuild(store, p, 1);
  ASSERT_EQ(list.nbr.size(), 1u);
  ASSERT_EQ(store.idOf[0], 0);  // id 0 is i
  for (int d = 0; d < 6; ++d) list.hist[d] = d + 1.0;
  std::swap(store.record(0)[0], store.record(1)[0]);
  list.rebuild(store, p, 1);
  ASSERT_EQ(list.nbr.size(), 1u);
  ASSERT_EQ(store.idOf[0], 1);  // now id 1 is i
  const std::vector<double> carried(list.hist.begin(), list.hist.end());
  EXPECT_EQ(carried, (std::vector<double>{-1, -2, -3, 4, 5, 6}));
}

}  // namespace
}  // namespace drumseg
