// run.h5 written by writeRunFile reads back through RunFileReader; the XDMF points at datasets
// that exist; identical input gives identical bytes (no HDF5 timestamps).
#include <gtest/gtest.h>

#include <regex>

#include "study/h5.h"
#include "study/run_file.h"
#include "test_util.h"

namespace drumseg::study {
namespace {

using testing::ScratchDir;
using testing::readText;

constexpr std::size_t kN = 5, kFrames = 4;

RunMeta sampleMeta() {
  RunMeta m;
  m.runId = "r-1";
  m.study = "t";
  m.label = "rpm=8";
  m.radius_m = 0.02;
  m.length_m = 0.004;
  m.rpm = 17.5;
  m.paperRpm = 8;
  m.volumeRatio = 1.0 / 3.0;
  m.bigDMin_m = 1.6e-3;
  m.bigDMax_m = 2e-3;
  m.smallDMin_m = 0.8e-3;
  m.smallDMax_m = 0.9e-3;
  m.dt_s = 2e-5;
  m.framesPerRevolution = 12;
  m.seed = 42;
  m.nBig = 2;
  m.nSmall = 3;
  m.paramsYaml = "drum:\n  radius_m: 0.02\n";
  m.particleRadius_m = {1e-3, 0.9e-3, 0.4e-3, 0.41e-3, 0.42e-3};
  m.species = {0, 0, 1, 1, 1};
  return m;
}

// Frame i, particle k, component c: a value we can check exactly in float32.
float valueAt(int field, std::size_t i, std::size_t k, int c) {
  return static_cast<float>(field * 1000 + i * 100 + k * 10 + c) * 0.25f;
}

void fillFrame(std::size_t i, FrameRecord& r) {
  r.step = static_cast<std::int64_t>(i) * 250;
  r.time_s = static_cast<double>(i) * 250 * 2e-5;
  r.drumAngle_rad = 0.1 * static_cast<double>(i);
  r.revolutions = r.time_s * 17.5 / 60;
  r.kineticEnergy_J = 1e-6 * static_cast<double>(i + 1);
  r.potentialEnergy_J = -2e-6;
  r.position.resize(3 * kN);
  r.velocity.resize(3 * kN);
  r.angularVelocity.resize(3 * kN);
  for (std::size_t k = 0; k < kN; ++k)
    for (int c = 0; c < 3; ++c) {
      r.position[3 * k + c] = valueAt(0, i, k, c);
      r.velocity[3 * k + c] = valueAt(1, i, k, c);
      r.angularVelocity[3 * k + c] = valueAt(2, i, k, c);
    }
}

Provenance sampleProvenance() {
  Provenance p;
  p.drumsegVersion = "0.1.0";
  p.host = "testhost";
  p.startTime = "2020-01-01T00:00:00Z";
  p.endTime = "2020-01-01T01:00:00Z";
  p.threads = 1;
  return p;
}

TEST(RunFile, RoundTripThroughTheReader) {
  ScratchDir d("runfile");
  const std::string path = d.file("run.h5");
  writeRunFile(path, sampleMeta(), sampleProvenance(), kFrames, fillFrame);
  ASSERT_TRUE(std::filesystem::exists(path));
  ASSERT_FALSE(std::filesystem::exists(path + ".tmp"));

  RunFileReader r(path);
  ASSERT_EQ(r.frameCount(), kFrames);
  const RunMeta& m = r.meta();
  EXPECT_EQ(m.particleCount(), kN);
  EXPECT_EQ(m.runId, "r-1");
  EXPECT_EQ(m.radius_m, 0.02);
  EXPECT_EQ(m.length_m, 0.004);
  EXPECT_EQ(m.rpm, 17.5);
  EXPECT_EQ(m.paperRpm, 8);
  EXPECT_EQ(m.volumeRatio, 1.0 / 3.0);
  EXPECT_EQ(m.smallDMax_m, 0.9e-3);
  EXPECT_EQ(m.framesPerRevolution, 12);
  EXPECT_EQ(m.seed, 42);
  EXPECT_EQ(m.paramsYaml, "drum:\n  radius_m: 0.02\n");
  EXPECT_EQ(r.provenance().host, "testhost");
  EXPECT_EQ(r.provenance().threads, 1);
  EXPECT_TRUE(r.hasVelocity());
  EXPECT_TRUE(r.hasAngularVelocity());
  FrameState s;
  for (std::size_t i = 0; i < kFrames; ++i) {
    EXPECT_EQ(r.frameStep(i), static_cast<std::int64_t>(i) * 250);
    EXPECT_DOUBLE_EQ(r.frameTime_s(i), static_cast<double>(i) * 250 * 2e-5);
    EXPECT_DOUBLE_EQ(r.frameRevolutions(i), r.frameTime_s(i) * 17.5 / 60);
    r.readFrame(i, s);
    ASSERT_EQ(s.size(), kN);
    for (std::size_t k = 0; k < kN; ++k)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(s.position[k][c], valueAt(0, i, k, c));
        EXPECT_EQ(s.velocity[k][c], valueAt(1, i, k, c));
        EXPECT_EQ(s.angularVelocity[k][c], valueAt(2, i, k, c));
      }
    EXPECT_EQ(s.species[1], Species::Big);
    EXPECT_EQ(s.species[2], Species::Small);
    EXPECT_EQ(s.radius_m[3], 0.41e-3);
  }
  const auto ke = r.observable("kinetic_energy");
  ASSERT_EQ(ke.size(), kFrames);
  EXPECT_DOUBLE_EQ(ke[2], 3e-6);
  EXPECT_THROW(r.observable("nonsense"), h5::Error);

  // H5MD header and the species names.
  h5::File f = h5::File::openReadOnly(path);
  h5::Handle g = h5::openGroup(f.id(), "h5md");
  h5::Handle sp(H5Dopen2(f.id(), "particles/all/species", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(h5::readStringListAttribute(sp.id(), "names"), (std::vector<std::string>{"big", "small"}));
  h5::Handle creator = h5::openGroup(f.id(), "h5md/creator");
  EXPECT_EQ(h5::readStringAttribute(creator.id(), "version"), "0.1.0");
}

TEST(RunFile, SameInputGivesSameBytes) {
  ScratchDir d("bytes");
  writeRunFile(d.file("a.h5"), sampleMeta(), sampleProvenance(), kFrames, fillFrame);
  writeRunFile(d.file("b.h5"), sampleMeta(), sampleProvenance(), kFrames, fillFrame);
  EXPECT_EQ(readText(d.file("a.h5")), readText(d.file("b.h5")));
}

TEST(RunFile, XdmfReferencesExistingDatasets) {
  ScratchDir d("xdmf");
  const std::string path = d.file("run.h5");
  writeRunFile(path, sampleMeta(), sampleProvenance(), kFrames, fillFrame);
  const std::string x = readText(d.file("run.xdmf"));
  h5::File f = h5::File::openReadOnly(path);
  const std::regex ref("run\\.h5:(/[A-Za-z_/]+)");
  int refs = 0;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), ref); it != std::sregex_iterator(); ++it, ++refs)
    EXPECT_TRUE(h5::exists(f.id(), (*it)[1].str())) << (*it)[1].str();
  // Per frame: position, radius, species, velocity, angular velocity.
  EXPECT_EQ(refs, static_cast<int>(5 * kFrames));
  const std::regex grid("<Grid Name=\"frame(\\d+)\"");
  EXPECT_EQ(std::distance(std::sregex_iterator(x.begin(), x.end(), grid), std::sregex_iterator()),
            static_cast<long>(kFrames));
  // Hyperslab of frame 2 starts at [2, 0, 0] and counts [1, N, 3].
  EXPECT_NE(x.find(">2 0 0 1 1 1 1 5 3<"), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"0.01\"/>"), std::string::npos);  // frame 2: 500 steps x 2e-5 s
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""), std::string::npos);
}

TEST(RunFile, ReaderNamesWhatIsMissing) {
  ScratchDir d("missing");
  const std::string path = d.file("bad.h5");
  {
    h5::File f = h5::File::create(path);
    h5::Handle g = h5::createGroup(f.id(), "particles/all/position");
    const std::vector<float> v(6, 0.f);
    h5::writeFloats(g.id(), "value", v, {1, 2, 3});
    h5::writeDoubles(g.id(), "time", std::vector<double>{0.0});
  }
  try {
    RunFileReader r(path);
    FAIL() << "a file without radius was accepted";
  } catch (const h5::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/all/radius"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RunFileReader(d.file("none.h5")), h5::Error);
}

}  // namespace
}  // namespace drumseg::study
