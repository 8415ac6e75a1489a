// The registry of contact laws, keyed by their `contact.model` name, and the face a law shows a
// Simulation: a ContactModel, whose virtual calls come once per step() call or rebuild, never
// per contact (law_engine.h instantiates every kernel for the law type).
//
// Built-in laws (linear, hertz_mindlin) are listed in contact_model.cpp. Another law, e.g. in a
// test, registers itself with one line beside its type:
//   DRUMSEG_REGISTER_CONTACT_LAW(ToyLaw);   // (law_engine.h)
// and is then chosen with params.contact.model = ToyLaw::kName.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/params.h"
#include "engine/simulation.h"

namespace drumseg {

struct EngineCore;

class ContactModel {
 public:
  virtual ~ContactModel() = default;
  // The per-entry terms of a new or restored neighbour list.
  virtual void listChanged(EngineCore& core) const = 0;
  // Forces at the current state, the springs untouched (the first step, after a restore).
  virtual void initialForces(EngineCore& core) const = 0;
  // nSteps steps (stops after a step with a health problem).
  virtual void run(EngineCore& core, std::int64_t nSteps) const = 0;
  // Elastic energy of every particle-particle and particle-wall contact (J).
  virtual double contactEnergy(const EngineCore& core) const = 0;
};

struct ContactLawEntry {
  std::string name;                // `contact.model`, or `model+rolling` (with_rolling.h)
  std::vector<double> historySwap;  // per history value: its factor when i and j swap
  void (*validate)(const SimParams&);            // its keys and the time-step rule
  CollisionPeriods (*periods)(const SimParams&);
  std::vector<double> (*fingerprint)(const SimParams&);
  std::unique_ptr<ContactModel> (*make)(const SimParams&);
};

// Adds a law; throws std::logic_error if its name is taken. Returns true (for a static
// initialiser).
bool registerContactLaw(const ContactLawEntry& entry);
// The law named `model`; throws ParameterError("contact.model") naming the registered ones.
const ContactLawEntry& contactLawEntry(const std::string& model);
// The law of `p`: contact.model with its contact.rolling.model (none: the model alone);
// throws ParameterError("contact.rolling.model") naming the rolling models of that law.
const ContactLawEntry& contactLawEntry(const SimParams& p);
// The contact models (names without a rolling part), and the rolling models one of them has
// ("none" first).
std::vector<std::string> contactLawNames();
std::vector<std::string> rollingModelNames(const std::string& model);

// The built-in laws' entries (defined beside their kernels' instantiations), and those of the
// built-in laws with each built-in rolling model (rolling_laws.cpp).
ContactLawEntry linearLawEntry();
ContactLawEntry hertzMindlinLawEntry();
std::vector<ContactLawEntry> rollingLawEntries();

}  // namespace drumseg
