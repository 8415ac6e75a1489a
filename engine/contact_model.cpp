// The registry of contact laws.
#include "engine/contact_model.h"

#include <stdexcept>

namespace drumseg {
namespace {

std::vector<ContactLawEntry>& registry() {
  static std::vector<ContactLawEntry> laws = [] {
    std::vector<ContactLawEntry> v = {linearLawEntry(), hertzMindlinLawEntry()};
    for (auto& e : rollingLawEntries()) v.push_back(std::move(e));
    return v;
  }();
  return laws;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

// A law with a rolling model is registered as "model+rolling".
constexpr char kRollingSeparator = '+';
constexpr const char* kNoRolling = "none";

}  // namespace

bool registerContactLaw(const ContactLawEntry& entry) {
  for (const auto& e : registry())
    if (e.name == entry.name) throw std::logic_error(std::string("contact law '") + entry.name + "' registered twice");
  registry().push_back(entry);
  return true;
}

const ContactLawEntry& contactLawEntry(const std::string& model) {
  for (const auto& e : registry())
    if (e.name == model) return e;
  throw ParameterError("contact.model",
                       std::string("'") + model + "' is not a contact model; registered: " + joined(contactLawNames()));
}

const ContactLawEntry& contactLawEntry(const SimParams& p) {
  const ContactLawEntry& base = contactLawEntry(p.contact.model);
  const std::string& rolling = p.contact.rolling.model;
  if (rolling == kNoRolling) return base;
  const std::string name = p.contact.model + kRollingSeparator + rolling;
  for (const auto& e : registry())
    if (e.name == name) return e;
  throw ParameterError("contact.rolling.model", "'" + rolling + "' is not a rolling model of contact.model '" +
                                                    p.contact.model + "'; registered: " +
                                                    joined(rollingModelNames(p.contact.model)));
}

std::vector<std::string> contactLawNames() {
  std::vector<std::string> names;
  for (const auto& e : registry())
    if (e.name.find(kRollingSeparator) == std::string::npos) names.push_back(e.name);
  return names;
}

std::vector<std::string> rollingModelNames(const std::string& model) {
  std::vector<std::string> names = {kNoRolling};
  const std::string prefix = model + kRollingSeparator;
  for (const auto& e : registry())
    if (e.name.starts_with(prefix)) names.push_back(e.name.substr(prefix.size()));
  return names;
}

}  // namespace drumseg
