// A contact law made a ContactModel: the step of the engine (velocity Verlet, the walls, the
// pairs, the sweep) instantiated for the law type, so that every contact is a compile-time
// call into the law (contact_law.h), and the registration of a law by its name.
//
// Order of one step (kick-drift-kick, translation and rotation):
//   v += F/m dt/2, w += T/I dt/2; x += v dt; F = m g + walls (advance, per particle);
//   drum angle += Omega dt; rebuild if any particle moved more than skin/2 since the last;
//   F += pairs (springs advanced with the half-step velocities, as LAMMPS does);
//   v += F/m dt/2, w += T/I dt/2 with a health check (secondHalfKick).
// Inside one step(n) call the last line is done together with the next step's advance, slab
// by slab, as soon as a slab's forces are complete (sweep.h): the two half kicks of one force,
// v = (v + a F) + a F, are the same operations as in two passes, and the state between calls
// is whole.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/contact_law.h"
#include "engine/contact_model.h"
#include "engine/engine_core.h"
#include "engine/pair_kernel.h"
#include "engine/wall_kernel.h"

namespace drumseg {

// Particles per piece of work in the per-particle passes: handed out dynamically, so a thread
// whose core is shared with another process does less of it.
inline constexpr int kParticleChunk = 1024;

template <ContactLaw Law>
class LawEngine final : public ContactModel {
 public:
  using Coefficients = typename Law::Coefficients;
  explicit LawEngine(const SimParams& p) : coef_(Law::coefficients(p)) {}

  void listChanged(EngineCore& core) const override {
    const NeighbourList& list = core.list;
    const auto& mass = core.store.mass;
    core.list.pairTerm.resize(list.nbr.size());
    double* term = core.list.pairTerm.data();
    const std::int64_t np = static_cast<std::int64_t>(core.n());
#pragma omp parallel for schedule(static) num_threads(core.threads)
    for (std::int64_t i = 0; i < np; ++i)
      for (std::int32_t k = list.offset[i]; k < list.offset[i + 1]; ++k)
        term[k] = Law::pairTerm(coef_, mass[i], mass[list.nbr[k]]);
  }

  void initialForces(EngineCore& core) const override {
    if (!core.list.valid) core.rebuildList(*this);
    if (core.store.recordWall) initialForcesT<true>(core);
    else initialForcesT<false>(core);
    core.forcesValid = true;
  }

  void run(EngineCore& core, std::int64_t nSteps) const override {
    if (nSteps <= 0) return;
    if (!core.forcesValid) {  // springs untouched; its problems count for the first step
      core.health.pairStep = core.stepCount + 1;
      initialForces(core);
    }
    if (core.store.recordWall) runT<true>(core, nSteps);
    else runT<false>(core, nSteps);
  }

  double contactEnergy(const EngineCore& core) const override {
    constexpr int W = Law::kHistoryWidth;
    const ParticleStore& ps = core.store;
    const NeighbourList& list = core.list;
    double e = 0.0;
    for (std::size_t i = 0; i < ps.n(); ++i) {
      const double* k = ps.record(i);
      const double x = k[0], y = k[1], z = k[2], r = k[3];
      core.walls.forEach([&](int w, const auto& wall) {
        const double delta = wall.overlap(x, y, z, r);
        if (delta <= 0.0) return;
        const auto h = loadHistory<typename Law::History>(ps.wallXi.data(), kWalls * W * i + W * w);
        e += Law::wallEnergy(coef_, ps.mass[i], r, delta, h);
      });
      if (!list.valid) continue;
      for (std::int32_t q = list.offset[i]; q < list.offset[i + 1]; ++q) {
        const std::int32_t j = list.nbr[q];
        const double* kj = ps.record(j);
        const double dx = x - kj[0], dy = y - kj[1], dz = z - kj[2];
        const double delta = r + kj[3] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (delta <= 0.0) continue;
        const auto h = loadHistory<typename Law::History>(list.hist.data(), W * q);
        e += Law::pairEnergy(coef_, ps.mass[i], ps.mass[j], r, kj[3], delta, h);
      }
    }
    return e;
  }

 private:
  // The sweep's work per slab (sweep.h).
  template <bool Record>
  class StepSlabs final : public SlabWork {
   public:
    StepSlabs(const LawEngine& law, EngineCore& core) : law_(law), core_(core) {}
    void pair(int s, PairBuffers& buffers) override { pairSlab<Law, true>(core_, law_.coef_, s, buffers); }
    // Slab t's second half kick and, with `next`, the next step's advance.
    double finish(int t, bool next) override {
      const double dt = core_.params.integration.dt_s, half = 0.5 * dt;
      const ParticleStore& ps = core_.store;
      double maxDisp2 = 0.0;
      for (std::int64_t i = core_.list.slabBegin[t]; i < core_.list.slabBegin[t + 1]; ++i) {
        const double a = half * ps.invMass[i], b = half * ps.invInertia[i];
        law_.secondHalfKick(core_, i, a, b);
        if (next) maxDisp2 = std::max(maxDisp2, law_.advance<Record>(core_, i, a, b, dt));
      }
      return maxDisp2;
    }

   private:
    const LawEngine& law_;
    EngineCore& core_;
  };

  // The first half kick, the drift and the walls and gravity at the new position of particle
  // i; returns its squared displacement since the last rebuild.
  template <bool Record>
  double advance(EngineCore& core, std::int64_t i, double a, double b, double dt) const {
    double* k = core.store.record(i);
    const double* built = &core.store.built[3 * i];
    double disp2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      k[kVel + d] += a * k[kFrc + d];
      k[kOmg + d] += b * k[kTrq + d];
      k[d] += dt * k[kVel + d];
      const double u = k[d] - built[d];
      disp2 += u * u;
    }
    bodyForce<Law, true, Record>(core, coef_, i);
    return disp2;
  }

  // v += F/m dt/2, w += T/I dt/2 with the forces at the end of the step; health check.
  static void secondHalfKick(EngineCore& core, std::int64_t i, double a, double b) {
    double* k = core.store.record(i);
    double sum = 0.0;
    for (int d = 0; d < 3; ++d) {
      k[kVel + d] += a * k[kFrc + d];
      k[kOmg + d] += b * k[kTrq + d];
      sum += k[kVel + d] + k[kOmg + d] + k[d];
    }
    if (!std::isfinite(sum)) [[unlikely]]
      core.health.record(HealthLog::kNonFinite, core.health.pairStep, core.store.idOf[i], -1, sum, 0.0);
  }

  // The forces of the current state (walls, gravity, then the pairs in the two-colour order
  // the sweep keeps), the springs untouched.
  template <bool Record>
  void initialForcesT(EngineCore& core) const {
    const std::int64_t np = static_cast<std::int64_t>(core.n());
    if (Record) core.store.wallRecord.resize(kWallRecordSlots * core.n(), 0.0);
#pragma omp parallel for schedule(dynamic, kParticleChunk) num_threads(core.threads)
    for (std::int64_t i = 0; i < np; ++i) bodyForce<Law, false, Record>(core, coef_, i);
    core.ensurePairBuffers();
    const int slabs = core.list.slabs();
#pragma omp parallel num_threads(core.threads)
    {
      PairBuffers& buffers = core.pairBuffers[omp_get_thread_num()];
      for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(dynamic, 1)
        for (int s = colour; s < slabs; s += 2) pairSlab<Law, false>(core, coef_, s, buffers);
      }
    }
  }

  // nSteps steps: an advance of all particles, then one sweep per step, each (but the last)
  // with the next step's advance. Stops after a step in which a problem was found (the state
  // is then not whole: some slabs may have advanced into the next step).
  template <bool Record>
  void runT(EngineCore& core, std::int64_t nSteps) const {
    if (Record) core.store.wallRecord.resize(kWallRecordSlots * core.n(), 0.0);
    const double halfSkin = 0.5 * core.params.integration.skin_m;
    const std::int64_t np = static_cast<std::int64_t>(core.n());
    const double dt = core.params.integration.dt_s, half = 0.5 * dt;
    const ParticleStore& ps = core.store;
    double maxDisp2 = 0.0;
#pragma omp parallel for schedule(dynamic, kParticleChunk) reduction(max : maxDisp2) num_threads(core.threads)
    for (std::int64_t i = 0; i < np; ++i)
      maxDisp2 = std::max(maxDisp2, advance<Record>(core, i, half * ps.invMass[i], half * ps.invInertia[i], dt));
    core.advanceClock();
    StepSlabs<Record> slabs(*this, core);
    for (std::int64_t q = 1;; ++q) {
      if (!core.list.valid || maxDisp2 > halfSkin * halfSkin) core.rebuildList(*this);
      const bool next = q < nSteps;
      core.health.pairStep = core.stepCount;
      core.ensurePairBuffers();
      maxDisp2 = core.sweep.run(slabs, core.list, core.threads, next, core.pairBuffers);
      if (core.health.failedBy(core.stepCount)) return;
      if (!next) return;
      core.advanceClock();
    }
  }

  Coefficients coef_;
};

// The registry entry of a law type.
template <ContactLaw Law>
ContactLawEntry lawEntry() {
  return {std::string(Law::kName), std::vector<double>(Law::kHistorySwap.begin(), Law::kHistorySwap.end()),
          &Law::validate, &Law::periods, &Law::fingerprint,
          [](const SimParams& p) -> std::unique_ptr<ContactModel> { return std::make_unique<LawEngine<Law>>(p); }};
}

}  // namespace drumseg

// Registers the law type `Law` (one line beside it, at namespace scope; contact_model.h).
#define DRUMSEG_REGISTER_CONTACT_LAW(Law) \
  [[maybe_unused]] static const bool drumsegContactLawRegistered_##Law = ::drumseg::registerContactLaw(::drumseg::lawEntry<Law>())
