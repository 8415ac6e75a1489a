// The composed parts: construction, clock, the rebuild and what follows it, energies.
#include "engine/engine_core.h"

#include <omp.h>

#include <cmath>
#include <numbers>

#include "engine/contact_model.h"
#include "engine/parameter_checks.h"

namespace drumseg {

EngineCore::EngineCore(const SimParams& p) : params(p), walls(p) {
  threads = p.integration.threads > 0 ? p.integration.threads : omp_get_max_threads();
  gravity[1] = -p.integration.gravity_mps2;
  setRpm(p.drum.rpm);
}

void EngineCore::setRpm(double rpm) {
  if (!(rpm >= 0.0) || !std::isfinite(rpm))
    throw ParameterError("drum.rpm", "value " + formatNumber(rpm) + " is outside the allowed range [0, inf)");
  params.drum.rpm = rpm;
  omegaDrum_radps = rpm * 2.0 * std::numbers::pi / 60.0;
}

void EngineCore::advanceClock() {
  ++stepCount;
  time_s = static_cast<double>(stepCount) * params.integration.dt_s;
  angle_rad += omegaDrum_radps * params.integration.dt_s;
}

void EngineCore::ensurePairBuffers() {
  if (static_cast<int>(pairBuffers.size()) < threads) pairBuffers.resize(threads);
  for (auto& b : pairBuffers) b.ensure(list.maxRowEntries, list.width);
}

void EngineCore::rebuildList(const ContactModel& model) {
  const double start = omp_get_wtime();
  list.rebuild(store, params, threads);
  model.listChanged(*this);
  sweep.plan(list, threads);
  list.rebuildSeconds += omp_get_wtime() - start;
}

void EngineCore::listRestored(const ContactModel& model) {
  list.measureRows();
  model.listChanged(*this);
  sweep.plan(list, threads);
}

double EngineCore::kineticEnergy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < n(); ++i) {
    const double* k = store.record(i);
    double v2 = 0, w2 = 0;
    for (int d = 0; d < 3; ++d) {
      v2 += k[kVel + d] * k[kVel + d];
      w2 += k[kOmg + d] * k[kOmg + d];
    }
    e += 0.5 * store.mass[i] * v2 + 0.5 * w2 / store.invInertia[i];
  }
  return e;
}

double EngineCore::gravityEnergy() const {
  const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
  const double support = std::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1]) * R +
                         std::abs(gravity[2]) * halfL;  // max over the cavity of g . p
  double e = 0.0;
  for (std::size_t i = 0; i < n(); ++i) {
    const double* k = store.record(i);
    const double gx = gravity[0] * k[0] + gravity[1] * k[1] + gravity[2] * k[2];
    e += store.mass[i] * (support - gx);
  }
  return e;
}

}  // namespace drumseg
