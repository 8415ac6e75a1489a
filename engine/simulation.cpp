// The DEM engine's public face over its parts (engine/README.md has the design): the
// particle store, the neighbour list, the walls, the sweep, health and checkpoints, composed
// in EngineCore, and the contact law chosen by params.contact.model (contact_model.h), whose
// kernels run the step.
#include "engine/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/checkpoint.h"
#include "engine/contact_model.h"
#include "engine/engine_core.h"
#include "engine/parameter_checks.h"
#include "engine/simulation_access.h"

namespace drumseg {

struct Simulation::Impl {
  EngineCore core;
  const ContactLawEntry* law;
  std::unique_ptr<ContactModel> model;

  explicit Impl(const SimParams& p) : core(validated(p)), law(&contactLawEntry(p)), model(law->make(p)) {
    core.setHistory(law->historySwap);
  }

  static const SimParams& validated(const SimParams& p) {
    p.validate();
    return p;
  }
  std::vector<double> fingerprint() const { return physicsFingerprint(core.params, law->fingerprint(core.params)); }
};

Simulation::Simulation(const SimParams& params) : impl_(std::make_unique<Impl>(params)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

const SimParams& Simulation::params() const { return impl_->core.params; }
CollisionPeriods Simulation::collisionPeriods() const { return impl_->law->periods(impl_->core.params); }
int Simulation::threads() const { return impl_->core.threads; }

std::int64_t Simulation::addParticle(const Eigen::Vector3d& position, double radius_m,
                                     Species species, const Eigen::Vector3d& velocity) {
  EngineCore& s = impl_->core;
  if (!(radius_m > 0.0) || !std::isfinite(radius_m))
    throw ParameterError("particle.radius_m",
                         "value " + formatNumber(radius_m) + " is outside the allowed range (0, inf)");
  if (2.0 * radius_m >= 2.0 * s.params.drum.radius_m)
    throw ParameterError("particle.radius_m", "value " + formatNumber(radius_m) +
                                                  " does not fit the drum: allowed (0, " +
                                                  formatNumber(s.params.drum.radius_m) + ")");
  const double rho = std::hypot(position.x(), position.y());
  if (!position.allFinite() || rho >= s.params.drum.radius_m ||
      std::abs(position.z()) >= 0.5 * s.params.drum.length_m)
    throw ParameterError("particle.position_m",
                         "(" + formatNumber(position.x()) + ", " + formatNumber(position.y()) + ", " +
                             formatNumber(position.z()) + ") is outside the drum (radius " +
                             formatNumber(s.params.drum.radius_m) + " m, |z| < " +
                             formatNumber(0.5 * s.params.drum.length_m) + " m)");
  if (!velocity.allFinite()) throw ParameterError("particle.velocity_mps", "non-finite velocity");
  if (s.n() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 16))
    throw std::length_error("too many particles");
  // Keep the springs of the existing contacts: save them by id before the list goes.
  if (s.list.valid) {
    s.list.historyKept = true;
    s.list.valid = false;
  }
  const std::int64_t id = static_cast<std::int64_t>(s.n());
  s.store.add(position, radius_m, species, velocity, s.params.material.density_kgpm3);
  s.forcesValid = false;
  return id;
}

std::size_t Simulation::particleCount() const { return impl_->core.n(); }
void Simulation::setRpm(double rpm) { impl_->core.setRpm(rpm); }
double Simulation::drumAngle_rad() const { return impl_->core.angle_rad; }

Health Simulation::step(std::int64_t nSteps) {
  EngineCore& s = impl_->core;
  s.health.clear();
  impl_->model->run(s, nSteps);
  return s.health.report(s.store, s.params, s.stepCount);
}

std::int64_t Simulation::stepCount() const { return impl_->core.stepCount; }
double Simulation::time_s() const { return impl_->core.time_s; }
double Simulation::kineticEnergy_J() const { return impl_->core.kineticEnergy(); }
double Simulation::potentialEnergy_J() const {
  return impl_->core.gravityEnergy() + impl_->model->contactEnergy(impl_->core);
}

void Simulation::copyState(FrameState& out) const {
  const ParticleStore& s = impl_->core.store;
  const std::size_t np = s.n();
  out.position.resize(np);
  out.velocity.resize(np);
  out.angularVelocity.resize(np);
  out.radius_m.resize(np);
  out.species.resize(np);
  for (std::size_t id = 0; id < np; ++id) {
    const std::size_t i = s.indexOf[id];
    const double* k = s.record(i);
    out.position[id] = {k[0], k[1], k[2]};
    out.velocity[id] = {k[kVel], k[kVel + 1], k[kVel + 2]};
    out.angularVelocity[id] = {k[kOmg], k[kOmg + 1], k[kOmg + 2]};
    out.radius_m[id] = k[3];
    out.species[id] = s.species[i];
  }
}

std::vector<std::uint8_t> Simulation::checkpoint() const {
  return writeCheckpoint(impl_->core, impl_->law->name, impl_->fingerprint());
}

void Simulation::restore(const std::vector<std::uint8_t>& bytes) {
  Impl& s = *impl_;
  // Into a fresh core (the caller's thread count: the slab colouring makes the result
  // independent of it), taken only once every check has passed.
  EngineCore t(s.core.params);
  t.setHistory(s.law->historySwap);
  t.threads = s.core.threads;
  t.store.recordWall = s.core.store.recordWall;
  t.portableDistance = s.core.portableDistance;
  readCheckpoint(bytes, s.law->name, s.fingerprint(), t);
  if (t.list.valid) t.listRestored(*s.model);
  s.core = std::move(t);
}

std::size_t Simulation::memoryBytes() const {
  const EngineCore& s = impl_->core;
  return s.store.memoryBytes() + s.list.memoryBytes();
}

// ------------------------------------------------------------------ test access

void SimulationAccess::setGravity(Simulation& sim, const Eigen::Vector3d& g) {
  for (int d = 0; d < 3; ++d) sim.impl_->core.gravity[d] = g[d];
  sim.impl_->core.forcesValid = false;
}

std::vector<std::pair<std::int64_t, std::int64_t>> SimulationAccess::neighbourPairs(Simulation& sim) {
  EngineCore& s = sim.impl_->core;
  s.rebuildList(*sim.impl_->model);
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t i = 0; i < s.n(); ++i)
    for (std::int32_t k = s.list.offset[i]; k < s.list.offset[i + 1]; ++k) {
      const std::int64_t a = s.store.idOf[i], b = s.store.idOf[s.list.nbr[k]];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

void SimulationAccess::setAngularVelocity(Simulation& sim, std::int64_t id, const Eigen::Vector3d& w_radps) {
  EngineCore& s = sim.impl_->core;
  double* k = s.store.record(s.store.indexOf.at(id));
  for (int d = 0; d < 3; ++d) k[kOmg + d] = w_radps[d];
  s.forcesValid = false;
}

void SimulationAccess::recordWallForces(Simulation& sim, bool on) { sim.impl_->core.store.recordWallForces(on); }

WallContactForce SimulationAccess::lastWallForce(const Simulation& sim, std::int64_t id, Wall wall) {
  const ParticleStore& s = sim.impl_->core.store;
  if (!s.recordWall) throw std::logic_error("lastWallForce: recordWallForces is off");
  const double* r = &s.wallRecord[kWallRecordSlots * s.indexOf.at(id) + 3 * static_cast<int>(wall)];
  return {r[0], r[1], r[2]};
}

Eigen::Vector3d SimulationAccess::wallSpring(const Simulation& sim, std::int64_t id, Wall wall) {
  const ParticleStore& s = sim.impl_->core.store;
  const double* r = &s.wallXi[s.wallSlots() * s.indexOf.at(id) + s.historyWidth * static_cast<int>(wall)];
  return {r[0], r[1], r[2]};
}

void SimulationAccess::usePortableDistancePass(Simulation& sim, bool on) { sim.impl_->core.portableDistance = on; }

std::size_t SimulationAccess::neighbourEntries(const Simulation& sim) { return sim.impl_->core.list.nbr.size(); }

std::int64_t SimulationAccess::rebuildCount(const Simulation& sim) { return sim.impl_->core.list.rebuilds; }

double SimulationAccess::rebuildSeconds(const Simulation& sim) { return sim.impl_->core.list.rebuildSeconds; }

}  // namespace drumseg
