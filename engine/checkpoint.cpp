// Checkpoint bytes: writing, reading, and the checks of a restore.
#include "engine/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <span>
#include <stdexcept>

#include "engine/parameter_checks.h"

namespace drumseg {
namespace {

constexpr char kMagicLinear[8] = {'D', 'S', 'E', 'N', 'G', 'C', 'K', '1'};
constexpr char kMagicNamed[8] = {'D', 'S', 'E', 'N', 'G', 'C', 'K', '2'};
// A law whose history is not the tangential spring's 3 values (e.g. with a rolling spring):
// its name and its history width.
constexpr char kMagicWidth[8] = {'D', 'S', 'E', 'N', 'G', 'C', 'K', '3'};
constexpr std::int32_t kFirstWidth = 3;  // the history width of the formats 1 and 2
constexpr const char* kLinearModel = "linear";

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  template <typename T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), p, p + sizeof(T));
  }
  template <typename T, typename A>
  void vec(const std::vector<T, A>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    out_.insert(out_.end(), p, p + sizeof(T) * v.size());
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in) : in_(in) {}
  template <typename T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <typename T, typename A>
  void vec(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (in_.size() - at_) / sizeof(T)) throw std::invalid_argument("checkpoint: truncated");
    v.resize(n);
    if (n) std::memcpy(v.data(), in_.data() + at_, sizeof(T) * n);
    at_ += sizeof(T) * n;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  void need(std::size_t k) {
    if (in_.size() - at_ < k) throw std::invalid_argument("checkpoint: truncated");
  }
  const std::vector<std::uint8_t>& in_;
  std::size_t at_ = 0;
};

// What restore() checks beyond the sizes: a checkpoint is written only from a healthy state,
// so every value is finite, every bead is inside the drum with a radius in (0, R), the ids are
// a permutation and a neighbour list is the one the engine's own rebuild could have made
// (its grid from the radii, slabs covering the particles, each entry a later particle of the
// same or the next slab). A crafted or damaged file that passes the checksum of its container
// then still cannot make the step index outside its arrays.
[[noreturn]] void badCheckpoint(const std::string& why) { throw std::invalid_argument("checkpoint: " + why); }

void requireFinite(const char* what, std::span<const double> v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k])) badCheckpoint(std::string(what) + "[" + std::to_string(k) + "] is not finite");
}

struct RestoredParticles {
  const std::vector<double>& pr;   // x y z r per particle
  const std::vector<double>& vel;  // 3 per particle
  const std::vector<double>& frc;  // 3 per particle
  std::size_t np;
};

// Mass and inertia as addParticle computes them (the same expressions, so the same bits), and a
// next step that keeps the bead within the drum's diameter of where it is: a state that moves a
// bead across the drum in one step could not have been written by a healthy run.
template <typename VM>
void checkDynamics(const RestoredParticles& p, const SimParams& params, const VM& mass, const VM& invMass,
                   const VM& invInertia) {
  const double dt = params.integration.dt_s, reach = 2.0 * params.drum.radius_m;
  for (std::size_t i = 0; i < p.np; ++i) {
    const double r = p.pr[4 * i + 3];
    const double m = params.material.density_kgpm3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (mass[i] != m || invMass[i] != 1.0 / m || invInertia[i] != 1.0 / (0.4 * m * r * r))
      badCheckpoint("particle " + std::to_string(i) + ": mass or inertia does not follow from its radius " + formatNumber(r) +
                    " m and the density");
    const double* v = &p.vel[3 * i];
    const double* f = &p.frc[3 * i];
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double kick = 0.5 * dt * std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) * invMass[i];
    if (!((speed + kick) * dt <= reach))
      badCheckpoint("particle " + std::to_string(i) + ": speed " + formatNumber(speed + kick) + " m/s crosses the drum (" +
                    formatNumber(reach) + " m) in one step of " + formatNumber(dt) + " s");
  }
}

void checkParticles(const RestoredParticles& p, const SimParams& params, const std::vector<Species>& species,
                    const std::vector<std::int32_t>& idOf) {
  const double R = params.drum.radius_m, halfL = 0.5 * params.drum.length_m;
  const DrumWalls walls(params);
  std::vector<std::uint8_t> seen(p.np, 0);
  for (std::size_t i = 0; i < p.np; ++i) {
    const double x = p.pr[4 * i], y = p.pr[4 * i + 1], z = p.pr[4 * i + 2], r = p.pr[4 * i + 3];
    if (!(r > 0.0) || !(r < R))
      badCheckpoint("particle " + std::to_string(i) + ": radius " + formatNumber(r) + " m outside (0, " + formatNumber(R) + ")");
    // The engine's escape test: a healthy state has every centre in the drum.
    if (walls.escaped(x, y, z))
      badCheckpoint("particle " + std::to_string(i) + " at (" + formatNumber(x) + ", " + formatNumber(y) + ", " + formatNumber(z) +
                    ") is outside the drum (radius " + formatNumber(R) + " m, |z| <= " + formatNumber(halfL) + " m)");
    if (species[i] != Species::Big && species[i] != Species::Small)
      badCheckpoint("particle " + std::to_string(i) + ": species " +
                    std::to_string(static_cast<int>(species[i])) + " is neither 0 (big) nor 1 (small)");
    const std::int32_t id = idOf[i];
    if (id < 0 || static_cast<std::size_t>(id) >= p.np || seen[id]++)
      badCheckpoint("the particle ids are not a permutation of 0.." + std::to_string(p.np - 1) + " (id " +
                    std::to_string(id) + " at index " + std::to_string(i) + ")");
  }
}

// offsets: n + 1 non-decreasing from 0 to entries.
template <typename V>
void checkOffsets(const V& offsets, std::size_t entries) {
  if (offsets.empty() || offsets[0] != 0 || static_cast<std::size_t>(offsets.back()) != entries)
    badCheckpoint("neighbour offsets do not run from 0 to the " + std::to_string(entries) + " entries");
  for (std::size_t k = 1; k < offsets.size(); ++k)
    if (offsets[k] < offsets[k - 1]) badCheckpoint("neighbour offsets decrease at " + std::to_string(k));
}

template <typename VO, typename VN>
void checkList(const RestoredParticles& p, const SimParams& params, int gridNx,
               const std::vector<std::int32_t>& slabBegin, const VO& nbrOffset, const VN& nbr) {
  double rMax = 0.0;
  for (std::size_t i = 0; i < p.np; ++i) rMax = std::max(rMax, p.pr[4 * i + 3]);
  const int grid = std::max(1, static_cast<int>(2.0 * params.drum.radius_m / (2.0 * rMax + params.integration.skin_m)));
  if (gridNx != grid)
    badCheckpoint("neighbour grid of " + std::to_string(gridNx) + " slabs, the radii give " + std::to_string(grid));
  checkOffsets(nbrOffset, nbr.size());
  if (slabBegin.front() != 0 || static_cast<std::size_t>(slabBegin.back()) != p.np)
    badCheckpoint("the slabs do not cover the " + std::to_string(p.np) + " particles");
  for (int s = 0; s < gridNx; ++s)
    if (slabBegin[s + 1] < slabBegin[s]) badCheckpoint("slab " + std::to_string(s + 1) + " begins before slab " + std::to_string(s));
  for (int s = 0; s < gridNx; ++s) {
    // The colouring lets slab s's pairs touch slabs s and s + 1 only.
    const std::int32_t reach = slabBegin[std::min(s + 2, gridNx)];
    for (std::int32_t i = slabBegin[s]; i < slabBegin[s + 1]; ++i)
      for (std::int32_t k = nbrOffset[i]; k < nbrOffset[i + 1]; ++k)
        if (nbr[k] <= i || nbr[k] >= reach)
          badCheckpoint("neighbour entry " + std::to_string(k) + " of particle " + std::to_string(i) + " (slab " +
                        std::to_string(s) + ") names particle " + std::to_string(nbr[k]) + ", outside (" +
                        std::to_string(i) + ", " + std::to_string(reach) + ")");
  }
}

// The list kept across addParticle: the rows of the first n' particles, entries below n'.
template <typename VO, typename VN>
void checkKeptHistory(const VO& nbrOffset, const VN& nbr) {
  checkOffsets(nbrOffset, nbr.size());
  const std::int64_t rows = static_cast<std::int64_t>(nbrOffset.size()) - 1;
  for (std::size_t k = 0; k < nbr.size(); ++k)
    if (nbr[k] < 0 || nbr[k] >= rows)
      badCheckpoint("kept neighbour entry " + std::to_string(k) + " names particle " + std::to_string(nbr[k]) +
                    " of " + std::to_string(rows));
}

}  // namespace

// The physics parameters a checkpoint must agree on (everything but threads and rpm), the
// law's own in the place the linear law's always had.
std::vector<double> physicsFingerprint(const SimParams& p, const std::vector<double>& lawFingerprint) {
  std::vector<double> f = {p.drum.radius_m,          p.drum.length_m,        p.big.dMin_m,
                           p.big.dMax_m,             p.small.dMin_m,         p.small.dMax_m,
                           p.material.density_kgpm3, p.material.restitution, p.material.muParticle,
                           p.material.muCylinder,    p.material.muFaceplate};
  f.insert(f.end(), lawFingerprint.begin(), lawFingerprint.end());
  f.insert(f.end(), {p.integration.dt_s, p.integration.gravity_mps2, p.integration.skin_m,
                     p.integration.maxOverlapFraction});
  return f;
}

std::vector<std::uint8_t> writeCheckpoint(const EngineCore& s, const std::string& model,
                                          const std::vector<double>& fingerprint) {
  std::vector<std::uint8_t> out;
  Writer w(out);
  const std::int32_t width = s.list.width;
  if (model == kLinearModel && width == kFirstWidth) {
    for (char c : kMagicLinear) w.pod(c);
  } else {
    for (char c : (width == kFirstWidth ? kMagicNamed : kMagicWidth)) w.pod(c);
    w.vec(std::vector<char>(model.begin(), model.end()));
    if (width != kFirstWidth) w.pod(width);
  }
  w.vec(fingerprint);
  w.pod(s.params.drum.rpm);
  w.pod(s.stepCount);
  w.pod(s.time_s);
  w.pod(s.angle_rad);
  w.pod(s.gravity);
  w.pod(s.list.rebuilds);
  const std::uint8_t flags = (s.list.valid ? 1 : 0) | (s.forcesValid ? 2 : 0) | (s.list.historyKept ? 4 : 0);
  w.pod(flags);
  // The format keeps the separate arrays of the first engine (x y z r; v; w; F; T).
  const ParticleStore& ps = s.store;
  w.vec(ps.unpack(0, 4));
  w.vec(ps.unpack(kVel, 3));
  w.vec(ps.unpack(kOmg, 3));
  w.vec(ps.unpack(kFrc, 3));
  w.vec(ps.unpack(kTrq, 3));
  w.vec(ps.mass);
  w.vec(ps.invMass);
  w.vec(ps.invInertia);
  w.vec(ps.species);
  w.vec(ps.idOf);
  w.vec(ps.built);
  w.vec(ps.wallXi);
  w.vec(s.list.offset);
  w.vec(s.list.nbr);
  w.vec(s.list.hist);
  w.vec(s.list.slabBegin);
  w.vec(s.list.cellStart);
  const int grid[3] = {s.list.gridNx, s.list.gridNy, s.list.gridNz};
  w.pod(grid);
  const double cells[3] = {s.list.cellX, s.list.cellY, s.list.cellZ};
  w.pod(cells);
  return out;
}

namespace {

// The model named by the header and its history width; the reader is left after it.
struct WrittenModel {
  std::string name;
  std::int32_t historyWidth = kFirstWidth;
};

WrittenModel readModel(Reader& r) {
  char magic[8];
  for (char& c : magic) r.pod(c);
  if (std::memcmp(magic, kMagicLinear, 8) == 0) return {kLinearModel};
  const bool named = std::memcmp(magic, kMagicNamed, 8) == 0, widthed = std::memcmp(magic, kMagicWidth, 8) == 0;
  if (!named && !widthed) badCheckpoint("not a drumseg engine checkpoint");
  std::vector<char> name;
  r.vec(name);
  WrittenModel m{std::string(name.begin(), name.end())};
  if (widthed) r.pod(m.historyWidth);
  return m;
}

// The particle arrays as stored, before they are checked and packed into records.
struct StoredArrays {
  std::vector<double> pr, vel, omg, frc, trq;
};

void readArrays(Reader& r, EngineCore& t, StoredArrays& a) {
  double rpm = 0;
  r.pod(rpm);
  t.setRpm(rpm);
  r.pod(t.stepCount);
  r.pod(t.time_s);
  r.pod(t.angle_rad);
  r.pod(t.gravity);
  r.pod(t.list.rebuilds);
  std::uint8_t flags = 0;
  r.pod(flags);
  t.list.valid = flags & 1;
  t.forcesValid = flags & 2;
  t.list.historyKept = flags & 4;
  ParticleStore& ps = t.store;
  r.vec(a.pr);
  r.vec(a.vel);
  r.vec(a.omg);
  r.vec(a.frc);
  r.vec(a.trq);
  r.vec(ps.mass);
  r.vec(ps.invMass);
  r.vec(ps.invInertia);
  r.vec(ps.species);
  r.vec(ps.idOf);
  r.vec(ps.built);
  r.vec(ps.wallXi);
  r.vec(t.list.offset);
  r.vec(t.list.nbr);
  r.vec(t.list.hist);
  r.vec(t.list.slabBegin);
  r.vec(t.list.cellStart);
  int grid[3];
  r.pod(grid);
  double cells[3];
  r.pod(cells);
  t.list.gridNx = grid[0];
  t.list.gridNy = grid[1];
  t.list.gridNz = grid[2];
  t.list.cellX = cells[0];
  t.list.cellY = cells[1];
  t.list.cellZ = cells[2];
  if (!r.done()) throw std::invalid_argument("checkpoint: inconsistent sizes");
}

void checkSizes(const EngineCore& t, const StoredArrays& a) {
  const ParticleStore& ps = t.store;
  const NeighbourList& l = t.list;
  const std::size_t np = ps.mass.size();
  if (a.pr.size() != 4 * np || a.vel.size() != 3 * np || a.omg.size() != 3 * np || a.frc.size() != 3 * np ||
      a.trq.size() != 3 * np || ps.idOf.size() != np || ps.built.size() != 3 * np ||
      ps.wallXi.size() != static_cast<std::size_t>(ps.wallSlots()) * np ||
      (l.valid && (l.offset.size() != np + 1 || l.hist.size() != static_cast<std::size_t>(l.width) * l.nbr.size() ||
                   static_cast<int>(l.slabBegin.size()) != l.gridNx + 1)) ||
      (l.historyKept && (l.offset.empty() || l.offset.size() > np + 1 ||
                         static_cast<std::size_t>(l.offset.back()) != l.nbr.size() ||
                         l.hist.size() != static_cast<std::size_t>(l.width) * l.nbr.size())))
    throw std::invalid_argument("checkpoint: inconsistent sizes");
  if (l.valid && l.historyKept) badCheckpoint("a valid list and a kept history at once");
}

void checkValues(const EngineCore& t, const StoredArrays& a) {
  const ParticleStore& ps = t.store;
  for (const auto& [what, v] : {std::pair<const char*, const std::vector<double>*>{"position/radius", &a.pr},
                                {"velocity", &a.vel}, {"angular velocity", &a.omg}, {"force", &a.frc},
                                {"torque", &a.trq}})
    requireFinite(what, *v);
  requireFinite("mass", ps.mass);
  requireFinite("inverse mass", ps.invMass);
  requireFinite("inverse inertia", ps.invInertia);
  requireFinite("list reference", ps.built);
  requireFinite("wall spring", ps.wallXi);
  requireFinite("spring", t.list.hist);
  requireFinite("gravity", t.gravity);
  if (!std::isfinite(t.time_s) || !std::isfinite(t.angle_rad)) badCheckpoint("time or drum angle is not finite");
  // Gravity (tests turn it) kicks every bead each step: the same bound as a bead's speed.
  const double g = std::sqrt(t.gravity[0] * t.gravity[0] + t.gravity[1] * t.gravity[1] + t.gravity[2] * t.gravity[2]);
  const double dt = t.params.integration.dt_s;
  if (!(g * dt * dt <= 2.0 * t.params.drum.radius_m))
    badCheckpoint("gravity of " + formatNumber(g) + " m/s^2 moves a bead across the drum in one step of " +
                  formatNumber(dt) + " s");
  const RestoredParticles particles{a.pr, a.vel, a.frc, ps.mass.size()};
  checkParticles(particles, t.params, ps.species, ps.idOf);
  checkDynamics(particles, t.params, ps.mass, ps.invMass, ps.invInertia);
  if (t.list.valid) checkList(particles, t.params, t.list.gridNx, t.list.slabBegin, t.list.offset, t.list.nbr);
  if (t.list.historyKept) checkKeptHistory(t.list.offset, t.list.nbr);
}

// The records and what the store derives: wall masks, the id map.
void packStore(ParticleStore& ps, const StoredArrays& a) {
  const std::size_t np = ps.mass.size();
  ps.kin.assign(kStride * np, 0.0);
  ps.pack(a.pr, 0, 4);
  ps.pack(a.vel, kVel, 3);
  ps.pack(a.omg, kOmg, 3);
  ps.pack(a.frc, kFrc, 3);
  ps.pack(a.trq, kTrq, 3);
  ps.wallMask.assign(np, 0);
  const int width = ps.historyWidth;
  for (std::size_t i = 0; i < np; ++i)
    for (int w = 0; w < kWalls; ++w)
      for (int d = 0; d < width; ++d)
        if (ps.wallXi[ps.wallSlots() * i + width * w + d] != 0.0) ps.wallMask[i] |= static_cast<std::uint8_t>(1u << w);
  ps.indexOf.assign(np, 0);
  for (std::size_t i = 0; i < np; ++i) ps.indexOf.at(ps.idOf[i]) = static_cast<std::int32_t>(i);
  if (ps.recordWall) ps.wallRecord.assign(kWallRecordSlots * np, 0.0);
}

}  // namespace

void readCheckpoint(const std::vector<std::uint8_t>& bytes, const std::string& model,
                    const std::vector<double>& fingerprint, EngineCore& t) {
  Reader r(bytes);
  const WrittenModel written = readModel(r);
  if (written.name != model)
    badCheckpoint(std::string("written by a simulation with contact law '") + written.name + "' (" +
                  std::to_string(written.historyWidth) + " history values per contact), this one has '" + model +
                  "' (" + std::to_string(t.list.width) + ")");
  if (written.historyWidth != t.list.width)
    badCheckpoint("contact law '" + model + "' with " + std::to_string(written.historyWidth) +
                  " history values per contact; this build's has " + std::to_string(t.list.width));
  std::vector<double> fp;
  r.vec(fp);
  if (fp.size() != fingerprint.size() || std::memcmp(fp.data(), fingerprint.data(), sizeof(double) * fp.size()) != 0)
    throw std::invalid_argument("checkpoint: written with other physics parameters than this Simulation's");
  StoredArrays a;
  readArrays(r, t, a);
  checkSizes(t, a);
  checkValues(t, a);
  packStore(t.store, a);
}

}  // namespace drumseg
