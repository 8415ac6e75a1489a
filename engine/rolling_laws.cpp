// The built-in laws with each built-in rolling model (with_rolling.h): linear (both stiffness
// modes under one name, as the linear law itself) and hertz_mindlin, with epsd2 and cdt.
#include "engine/hertz_mindlin_law.h"
#include "engine/law_engine.h"
#include "engine/linear_law.h"
#include "engine/with_rolling.h"

namespace drumseg {
namespace {

template <class Rolling>
ContactLawEntry linearWith() {
  ContactLawEntry entry = lawEntry<WithRolling<LinearFixedLaw, Rolling>>();
  entry.make = [](const SimParams& p) -> std::unique_ptr<ContactModel> {
    if (p.contact.collisionTime_s > 0.0) return std::make_unique<LawEngine<WithRolling<LinearPerPairLaw, Rolling>>>(p);
    return std::make_unique<LawEngine<WithRolling<LinearFixedLaw, Rolling>>>(p);
  };
  return entry;
}

}  // namespace

std::vector<ContactLawEntry> rollingLawEntries() {
  return {linearWith<Epsd2Rolling>(), linearWith<CdtRolling>(), lawEntry<WithRolling<HertzMindlinLaw, Epsd2Rolling>>(),
          lawEntry<WithRolling<HertzMindlinLaw, CdtRolling>>()};
}

}  // namespace drumseg
