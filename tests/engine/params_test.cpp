// Parameter validation: refused values are named with the value and the allowed range.
#include <gtest/gtest.h>

#include "engine/simulation.h"
#include "tests/engine/engine_test_util.h"

namespace drumseg {
namespace {

using testing::testParams;

// Expects validate() to throw ParameterError for `field` with `value` in the message.
template <typename F>
void expectRefused(F&& build, const std::string& field, const std::string& value) {
  try {
    build();
    ADD_FAILURE() << field << " was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("range"), std::string::npos) << e.what();
  }
}

TEST(Params, DefaultsArePaperValuesAndValid) {
  SimParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.material.muCylinder, 0.9);
  EXPECT_NO_THROW(FillParams{}.validate());
}

TEST(Params, RefusesOutOfRangeValuesNamingThem) {
  expectRefused([] { SimParams p; p.big.dMin_m = -1e-3; p.validate(); }, "big.dMin_m", "-0.001");
  expectRefused([] { SimParams p; p.small.dMax_m = 0.5e-3; p.validate(); }, "small.dMax_m", "0.0005");
  expectRefused([] { SimParams p; p.material.muParticle = -0.1; p.validate(); }, "material.muParticle", "-0.1");
  expectRefused([] { SimParams p; p.material.muCylinder = -1; p.validate(); }, "material.muCylinder", "-1");
  expectRefused([] { SimParams p; p.material.restitution = 1.2; p.validate(); }, "material.restitution", "1.2");
  expectRefused([] { SimParams p; p.material.restitution = 0; p.validate(); }, "material.restitution", "0");
  expectRefused([] { SimParams p; p.drum.rpm = -2; p.validate(); }, "drum.rpm", "-2");
  expectRefused([] { SimParams p; p.drum.length_m = 1.5e-3; p.validate(); }, "big.dMax_m", "0.002");
  expectRefused([] { SimParams p; p.contact.kn_Npm = 0; p.validate(); }, "contact.kn_Npm", "0");
  expectRefused([] { SimParams p; p.integration.skin_m = -1; p.validate(); }, "integration.skin_m", "-1");
  expectRefused([] { FillParams f; f.fillFraction = 1.2; f.validate(); }, "fill.fillFraction", "1.2");
  expectRefused([] { FillParams f; f.volumeRatio = -1; f.validate(); }, "fill.volumeRatio", "-1");
  expectRefused([] { FillParams f; f.packingFraction = 0.8; f.validate(); }, "fill.packingFraction", "0.8");
  expectRefused([] { SimParams p; p.material.density_kgpm3 = std::nan(""); p.validate(); },
                "material.density_kgpm3", "nan");
}

TEST(Params, RefusesTimeStepAboveATenthOfTheSmallestCollisionPeriodWithTheNumbers) {
  SimParams p;
  p.integration.dt_s = 3e-5;  // small-small period is 2.03e-4 s
  try {
    p.validate();
    ADD_FAILURE() << "dt accepted";
  } catch (const ParameterError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.field(), "integration.dt_s");
    EXPECT_NE(m.find("3e-05"), std::string::npos) << m;
    EXPECT_NE(m.find("0.000203"), std::string::npos) << m;  // the smallest period
    EXPECT_NE(m.find("2.03"), std::string::npos) << m;      // the limit 2.03e-05
  }
  // A stiffer contact shortens the periods: kn = 800 needs dt <= 6.4e-6 s.
  SimParams q;
  q.contact.kn_Npm = 800;
  q.contact.kt_Npm = 800 * 2.0 / 7.0;
  EXPECT_THROW(q.validate(), ParameterError);
  q.integration.dt_s = 6e-6;
  EXPECT_NO_THROW(q.validate());
}

TEST(Params, SimulationRefusesBadParticles) {
  Simulation sim(testParams());
  expectRefused([&] { sim.addParticle({0, 0, 0}, -1e-3, Species::Big); }, "particle.radius_m", "-0.001");
  EXPECT_THROW(sim.addParticle({0.2, 0, 0}, 1e-3, Species::Big), ParameterError);
  EXPECT_THROW(sim.setRpm(-1), ParameterError);
  SimParams bad = testParams();
  bad.material.muFaceplate = -0.4;
  EXPECT_THROW(Simulation{bad}, ParameterError);
}

}  // namespace
}  // namespace drumseg
