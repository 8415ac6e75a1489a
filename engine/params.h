// Parameter structs of the DEM engine: plain data, SI units, defaults = the paper (Table 2).
// Built from YAML only in study/; the engine validates them (validate()) and throws
// ParameterError naming the field, the value and the allowed range.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace drumseg {

// Invalid user input. `field` is the dotted parameter name (e.g. "contact.kn_Npm"); the study
// layer maps it back to the YAML file and line.
class ParameterError : public std::runtime_error {
 public:
  ParameterError(std::string field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// Drum axis along z, centre at the origin, faceplates at z = -L/2 (back, steel) and z = +L/2
// (front, acrylic). The drum turns as one rigid body about +z at `rpm`: counter-clockwise seen
// from the front (+z), so the bottom wall moves towards +x and the bed rises on the +x side.
struct DrumParams {
  double radius_m = 0.1;   // cylinder radius R
  double length_m = 0.01;  // faceplate spacing L
  double rpm = 0.0;        // rotation speed, revolutions per minute, >= 0
};

// Bead diameters are uniform in [dMin_m, dMax_m].
struct SpeciesParams {
  double dMin_m = 0.0;
  double dMax_m = 0.0;
};

struct MaterialParams {
  double density_kgpm3 = 2500.0;
  double restitution = 0.9;     // normal and tangential, every pair and wall, in (0, 1]
  double muParticle = 0.4;      // particle-particle sliding friction
  double muCylinder = 0.9;      // particle-cylinder wall
  double muFaceplate = 0.4;     // particle-faceplate (both plates)
  // Rolling friction coefficients mu_r (dimensionless, >= 0): the rolling torque is limited to
  // mu_r R* |F_n|. Used only with a rolling model (contact.rolling.model), none by default.
  double rollingParticle = 0.0;   // particle-particle
  double rollingCylinder = 0.0;   // particle-cylinder
  double rollingFaceplate = 0.0;  // particle-faceplate (both plates)
};

// The contact law (engine/contact_model.h lists the registered ones) and its parameters.
// `linear` (the paper's): fixed kn/kt (N/m) for every pair, or, when collisionTime_s > 0, each
// pair's kn from that normal collision period and its effective mass (kt = ktOverKn * kn).
// `hertz_mindlin`: Young's modulus and Poisson ratio of the beads (and walls).
// Rolling resistance (with_rolling.h): "none" (the paper's), "epsd2" (an elastic-plastic
// rolling spring, k_r = k_t R*^2, no dashpot) or "cdt" (a constant torque mu_r R* |F_n|
// against the relative rolling).
struct RollingParams {
  std::string model = "none";
};

struct ContactParams {
  std::string model = "linear";
  RollingParams rolling;
  double kn_Npm = 80.0;
  double kt_Npm = 80.0 * 2.0 / 7.0;
  double collisionTime_s = 0.0;  // > 0: derive kn per pair from it
  double ktOverKn = 2.0 / 7.0;   // used with collisionTime_s
  double youngsModulus_Pa = 63e9;  // hertz_mindlin: soda-lime glass
  double poissonRatio = 0.22;      // hertz_mindlin: soda-lime glass, in (-1, 0.5)
};

struct IntegrationParams {
  double dt_s = 2e-5;
  double gravity_mps2 = 9.81;          // along -y
  double skin_m = 2e-4;                // Verlet skin of the neighbour list
  double maxOverlapFraction = 0.25;    // health: overlap / smaller radius above this stops the run
  int threads = 0;                     // OpenMP threads, 0 = all available
};

struct SimParams {
  DrumParams drum;
  SpeciesParams big{1.6e-3, 2.0e-3};
  SpeciesParams small{0.8e-3, 0.9e-3};
  MaterialParams material;
  ContactParams contact;
  IntegrationParams integration;

  // Throws ParameterError for any value out of range (negative radius, friction < 0, an
  // unknown contact model, dt above the contact law's share of its shortest period, ...).
  void validate() const;
};

// Initial bed: the computed numbers of big and small beads, inserted without overlap in the
// lower part of the drum, settled at rest, levelled to the fill line, settled again.
struct FillParams {
  double fillFraction = 0.5;        // share of the drum cross-section under the fill line, (0, 1)
  double volumeRatio = 1.0;         // small : big solid volume, > 0
  double packingFraction = 0.6;     // assumed bed packing, used to count the beads, (0, 0.74]
  std::uint64_t seed = 1;
  double settleKineticEnergy_J = 1e-10;  // mean kinetic energy per particle that counts as settled
  double maxSettleTime_s = 3.0;          // simulated time limit of each settling phase

  void validate() const;
};

}  // namespace drumseg
