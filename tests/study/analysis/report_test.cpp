#include "study/analysis/report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "study/analysis/regime.h"

namespace drumseg::analysis {
namespace {

RunSummary run(double rpm, double ratio, double m, double radial, double steadyRev) {
  RunSummary r;
  r.run = "rpm" + std::to_string(static_cast<int>(rpm)) + "_r" + std::to_string(ratio);
  r.rpm = rpm;
  r.volumeRatio = ratio;
  r.froude = froudeNumber(0.1, rpm);
  r.regime = rpm <= 2 ? "slumping" : rpm <= 4 ? "rolling" : rpm <= 32 ? "cascading"
                                                                      : "cataracting";  // paper's
  r.reposeAngle_deg = 33.9;
  r.reposeSpread_deg = 0.4;
  r.weightedLaceyBulk = m;
  r.weightedLaceySurface = m * 0.9;
  r.laceyBulk = 1 - m;
  r.laceySurface = NAN;
  r.petals = rpm == 2 ? 7 : 0;
  r.radialSegregation = radial;
  r.activeLayerThickness_m = 0.01;
  r.steadyStateTime_s = steadyRev * 60 / rpm;
  r.steadyStateRevolutions = steadyRev;
  return r;
}

// A study that behaves like the paper: M falls with rpm in rolling/cascading, little ratio
// effect there, reverse segregation at 80 rpm, M falls with the ratio when cataracting, slower
// steady state there.
std::vector<RunSummary> paperLike() {
  std::vector<RunSummary> runs;
  const double mFlow[] = {0.30, 0.25, 0.20, 0.15};  // 4, 8, 16, 32 rpm
  const double rpms[] = {4, 8, 16, 32};
  for (double ratio : {1.0, 0.5, 1.0 / 3.0}) {
    runs.push_back(run(2, ratio, 0.35, 0.8, 3));
    for (int i = 0; i < 4; ++i) runs.push_back(run(rpms[i], ratio, mFlow[i] * (1 + 0.05 * ratio), 0.6, 3));
    runs.push_back(run(56, ratio, 0.12 * ratio + 0.02, 0.2, 6));
    runs.push_back(run(80, ratio, 0.10 * ratio + 0.02, -0.3, 7));
  }
  return runs;
}

TEST(Report, CsvHeaderAndRowsLineUp) {
  RunSummary r = run(2, 1, 0.3, 0.5, 2);
  r.run = "a,b";
  const std::string header = summaryCsvHeader(), row = summaryCsvRow(r);
  // The quoted name holds one comma of its own.
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(row.begin(), row.end(), ',') - 1);
  EXPECT_EQ(row.rfind("\"a,b\",2,1,", 0), 0u) << row;
  EXPECT_NE(row.find(",slumping,"), std::string::npos);
  EXPECT_NE(row.find(",nan,"), std::string::npos);  // laceySurface
  std::ostringstream csv;
  const std::vector<RunSummary> two = {r, r};
  writeSummaryCsv(csv, two);
  const std::string text = csv.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

TEST(Report, PaperLikeStudyReproducesEveryFinding) {
  const auto runs = paperLike();
  const auto findings = paperFindings(runs);
  ASSERT_EQ(findings.size(), 6u);
  for (const auto& f : findings) EXPECT_EQ(f.verdict, "reproduced") << f.claim << " " << f.evidence;
  std::ostringstream md;
  writePaperComparison(md, runs);
  EXPECT_NE(md.str().find("| sun-pattern petals, 2 rpm, ratio 1 | 7 | 7 | 7 |"), std::string::npos)
      << md.str();
  EXPECT_NE(md.str().find("| flow regime, 32 rpm | cascading (Fr = 0.114) | cascading"),
            std::string::npos)
      << md.str();
}

TEST(Report, ContraryNumbersAreNotReproducedAndMissingRunsNotTested) {
  auto runs = paperLike();
  for (auto& r : runs) {
    if (r.rpm == 80) r.radialSegregation = 0.4;                 // no reverse segregation
    if (r.regime == "cascading") r.weightedLaceyBulk = r.rpm;  // M grows with rpm
  }
  const auto f = paperFindings(runs);
  EXPECT_EQ(f[0].verdict, "not reproduced");
  EXPECT_EQ(f[1].verdict, "not reproduced");
  EXPECT_EQ(f[2].verdict, "reproduced");
  const std::vector<RunSummary> only2 = {run(2, 1, 0.3, 0.5, 2)};
  for (const auto& g : paperFindings(only2)) EXPECT_EQ(g.verdict, "not tested") << g.claim;
}

}  // namespace
}  // namespace drumseg::analysis
