// The particle store: appending, the rebuild's permutation, the checkpoint's plain arrays.
#include "engine/particle_store.h"

#include <algorithm>
#include <numbers>

namespace drumseg {

void ParticleStore::add(const Eigen::Vector3d& position, double radius_m, Species sp, const Eigen::Vector3d& velocity,
                        double density_kgpm3) {
  const std::int32_t id = static_cast<std::int32_t>(n());
  const double m = density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  kin.insert(kin.end(), {position.x(), position.y(), position.z(), radius_m, velocity.x(), velocity.y(),
                         velocity.z(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
  built.insert(built.end(), {position.x(), position.y(), position.z()});
  wallXi.insert(wallXi.end(), wallSlots(), 0.0);
  wallMask.push_back(0);
  if (recordWall) wallRecord.insert(wallRecord.end(), kWallRecordSlots, 0.0);
  mass.push_back(m);
  invMass.push_back(1.0 / m);
  invInertia.push_back(1.0 / (0.4 * m * radius_m * radius_m));  // I = 2/5 m r^2
  species.push_back(sp);
  idOf.push_back(id);
  indexOf.push_back(id);
}

// One parallel pass over every array into the spares, which are then swapped in.
void ParticleStore::permute(const std::vector<std::int32_t>& perm, int threads) {
  const std::size_t np = n();
  const std::int64_t npi = static_cast<std::int64_t>(np);
  Spares& b = spares_;
  b.kin.resize(kin.size());
  b.wallXi.resize(wallXi.size());
  b.mass.resize(np);
  b.invMass.resize(np);
  b.invInertia.resize(np);
  b.species.resize(np);
  b.idOf.resize(np);
  b.wallMask.resize(np);
  if (recordWall) b.wallRecord.resize(wallRecord.size());
  built.resize(3 * np);
  scanPoints.resize(4 * np);
  const bool rec = recordWall;
  const int slots = wallSlots();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < npi; ++i) {
    const std::int64_t q = perm[i];
    std::copy_n(&kin[kStride * q], kStride, &b.kin[kStride * i]);
    std::copy_n(&wallXi[slots * q], slots, &b.wallXi[slots * i]);
    b.mass[i] = mass[q];
    b.invMass[i] = invMass[q];
    b.invInertia[i] = invInertia[q];
    b.species[i] = species[q];
    b.idOf[i] = idOf[q];
    b.wallMask[i] = wallMask[q];
    indexOf[idOf[q]] = static_cast<std::int32_t>(i);
    if (rec) std::copy_n(&wallRecord[kWallRecordSlots * q], kWallRecordSlots, &b.wallRecord[kWallRecordSlots * i]);
    std::copy_n(&kin[kStride * q], 3, &built[3 * i]);
    std::copy_n(&kin[kStride * q], 4, &scanPoints[4 * i]);
  }
  kin.swap(b.kin);
  wallXi.swap(b.wallXi);
  mass.swap(b.mass);
  invMass.swap(b.invMass);
  invInertia.swap(b.invInertia);
  species.swap(b.species);
  idOf.swap(b.idOf);
  wallMask.swap(b.wallMask);
  if (rec) wallRecord.swap(b.wallRecord);
}

void ParticleStore::recordWallForces(bool on) {
  recordWall = on;
  wallRecord.assign(on ? kWallRecordSlots * n() : 0, 0.0);
}

std::vector<double> ParticleStore::unpack(int offset, int width) const {
  std::vector<double> out(width * n());
  for (std::size_t i = 0; i < n(); ++i)
    for (int d = 0; d < width; ++d) out[width * i + d] = kin[kStride * i + offset + d];
  return out;
}

void ParticleStore::pack(const std::vector<double>& in, int offset, int width) {
  for (std::size_t i = 0; i < n(); ++i)
    for (int d = 0; d < width; ++d) kin[kStride * i + offset + d] = in[width * i + d];
}

std::size_t ParticleStore::memoryBytes() const {
  const Spares& s = spares_;
  return arrayBytes(kin) + arrayBytes(mass) + arrayBytes(invMass) + arrayBytes(invInertia) + arrayBytes(species) +
         arrayBytes(idOf) + arrayBytes(indexOf) + arrayBytes(built) + arrayBytes(scanPoints) + arrayBytes(wallXi) +
         arrayBytes(wallMask) + arrayBytes(wallRecord) + arrayBytes(s.kin) + arrayBytes(s.wallXi) +
         arrayBytes(s.mass) + arrayBytes(s.invMass) + arrayBytes(s.invInertia) + arrayBytes(s.species) +
         arrayBytes(s.idOf) + arrayBytes(s.wallMask) + arrayBytes(s.wallRecord);
}

}  // namespace drumseg
