// End to end on studies/ci.yaml, as a user runs it: `drumseg plan`, then make on the generated
// study.mk with two jobs (beds, runs, analyses, figures), then checks of what came out: every
// run's run.h5 and analysis, summary.csv, paper_comparison.md, the figure set and index.html,
// and the physics the paper reports at the two ends of the speed range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "render/ticks.h"
#include "study/analysis/petals.h"
#include "study/analysis_steps/analyze.h"
#include "study/config/config.h"
#include "study/figures/figures.h"
#include "study/storage/run_file.h"
#include "study/orchestration/runner.h"
#include "browser_check.h"

namespace fs = std::filesystem;
using namespace drumseg::study;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const RunAnalysis* findRun(const std::vector<RunAnalysis>& runs, double paperRpm, double ratio) {
  for (const auto& r : runs)
    if (std::fabs(r.paperRpm - paperRpm) < 1e-6 && std::fabs(r.volumeRatio - ratio) < 1e-6)
      return &r;
  return nullptr;
}

// The findings table of paper_comparison.md: every verdict cell is exactly one of the five
// words, and the two radial findings say what the interval printed beside them says (ci.yaml
// has one run per case: the intervals are each run's own window error, "1 bed").
void checkVerdicts(const std::string& md) {
  const std::set<std::string> words = {"reproduced", "contradicted", "not resolved",
                                       "not resolved (1 bed)", "not tested"};
  const std::size_t table = md.find("| finding | verdict | evidence |");
  ASSERT_NE(table, std::string::npos) << md;
  std::istringstream rows(md.substr(table));
  std::string line;
  std::getline(rows, line);
  std::getline(rows, line);  // |---|
  int findings = 0;
  while (std::getline(rows, line) && line.starts_with("| ")) {
    const std::size_t a = line.find(" | "), b = line.find(" | ", a + 3);
    ASSERT_NE(b, std::string::npos) << line;
    const std::string claim = line.substr(2, a - 2), verdict = line.substr(a + 3, b - a - 3);
    EXPECT_TRUE(words.count(verdict)) << "verdict '" << verdict << "' in: " << line;
    const std::size_t change = line.find(": change "), control = line.find("final minus the shuffled-label control ");
    if (line.find("radial core index ") != std::string::npos && words.count(verdict) && verdict != "not tested") {
      ASSERT_NE(change, std::string::npos) << line;
      ASSERT_NE(control, std::string::npos) << line;
      double value = 0, low = 0, high = 0, cValue = 0, cLow = 0, cHigh = 0;
      ASSERT_EQ(std::sscanf(line.c_str() + change, ": change %lf [%lf, %lf]", &value, &low, &high), 3) << line;
      ASSERT_EQ(std::sscanf(line.c_str() + control, "final minus the shuffled-label control %lf [%lf, %lf]", &cValue,
                            &cLow, &cHigh),
                3)
          << line;
      const bool reverseClaim = claim.starts_with("Reverse");  // < 0 is the paper's effect
      const bool changeWay = reverseClaim ? high < 0 : low > 0, otherWay = reverseClaim ? low > 0 : high < 0;
      const bool controlWay = reverseClaim ? cHigh < 0 : cLow > 0;
      EXPECT_EQ(verdict, otherWay                  ? "contradicted"
                         : changeWay && controlWay ? "reproduced"
                                                   : "not resolved (1 bed)")
          << line;
    }
    ++findings;
  }
  EXPECT_EQ(findings, 11);
}

// "revolutions 1-1.5", as Fig. 8's caption writes the averaged window of run a.
std::string windowOf(const RunAnalysis& a) {
  return "revolutions " + drumseg::render::humanNumber(a.revolutions[a.steadyFirstFrame]) + "-" +
         drumseg::render::humanNumber(a.revolutions.back());
}

// The captions say what the figures hold: the petals counted and marked (Fig. 5), the averaged
// windows shaded (Fig. 8), the axis Fig. 12 has, and the sub-images photo_validation.png frames.
void checkCaptions(const std::string& index, const std::string& comparison,
                   const RunAnalysis& slow, const RunAnalysis& fast) {
  const int petals = static_cast<int>(drumseg::analysis::petalAngles(slow.petals).size());
  EXPECT_EQ(petals, slow.summary.petals);
  if (petals > 0) {
    EXPECT_NE(index.find(std::to_string(petals) + (petals == 1 ? " petal" : " petals") +
                         " counted (paper: seven after ten revolutions), each marked"),
              std::string::npos);
  }
  for (const RunAnalysis* a : {&slow, &fast})
    EXPECT_NE(index.find(windowOf(*a)), std::string::npos) << windowOf(*a);
  std::vector<double> t = slow.profile.temperature_m2ps2;
  t.insert(t.end(), fast.profile.temperature_m2ps2.begin(), fast.profile.temperature_m2ps2.end());
  EXPECT_EQ(index.find("log axis: the temperatures span") != std::string::npos,
            drumseg::render::spansDecades(t));
  int subImages = -1;
  const std::size_t at = comparison.find(" sub-images of ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t open = comparison.rfind('(', at);
  // "| drumseg (N sub-images of 150 px) |", the validation table's header.
  ASSERT_EQ(std::sscanf(comparison.c_str() + open, "(%d", &subImages), 1);
  if (subImages == 0) {
    EXPECT_NE(index.find("no sub-image framed"), std::string::npos);
    EXPECT_EQ(index.find("19 random"), std::string::npos);
  } else {
    EXPECT_NE(index.find("the " + std::to_string(subImages) + " random"), std::string::npos);
  }
}

}  // namespace

TEST(EndToEnd, CiStudyGivesRunsAnalysesFiguresAndThePapersTrends) {
  unsetenv("DISPLAY");
  const fs::path src = DRUMSEG_SOURCE_DIR;
  const fs::path drumseg = fs::path(DRUMSEG_BINARY_DIR) / "drumseg";
  const fs::path out = fs::path(DRUMSEG_BINARY_DIR) / "e2e_ci";
  ASSERT_TRUE(fs::exists(drumseg)) << drumseg;
  fs::remove_all(out);
  const std::string study = (src / "studies" / "ci.yaml").string();

  // Shell words in single quotes (the paths hold no quote).
  // (Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.)
  auto q = [](const fs::path& p) {
    std::string w(1, '\'');
    w += p.string();
    w += '\'';
    return w;
  };
  auto cat = [](std::initializer_list<std::string> parts) {
    std::string s;
    for (const auto& p : parts) s += p;
    return s;
  };
  const std::string plan = cat({q(drumseg), " plan ", q(study), " --out ", q(out),
                                " --no-calibrate > ", q(out.string() + ".plan.log"), " 2>&1"});
  ASSERT_EQ(std::system(plan.c_str()), 0) << slurp(out.string() + ".plan.log");
  const std::string make = cat({"make --no-print-directory -j2 -f ", q(out / "study.mk"), " all > ",
                                q(out.string() + ".make.log"), " 2>&1"});
  ASSERT_EQ(std::system(make.c_str()), 0) << slurp(out.string() + ".make.log");

  const StudySpec spec = loadStudy(study);
  ASSERT_EQ(spec.runs.size(), 4u);
  std::vector<RunAnalysis> analyses;
  for (const RunSpec& run : spec.runs) {
    const fs::path dir = runDirectory(out, run.id);
    ASSERT_TRUE(fs::exists(dir / "run.h5")) << dir;
    ASSERT_TRUE(fs::exists(dir / "run.xdmf")) << dir;
    ASSERT_TRUE(fs::exists(dir / "lacey.csv")) << dir;
    RunFileReader reader((dir / "run.h5").string());
    // revolutions x frames per revolution, plus the settled bed
    EXPECT_EQ(static_cast<std::int64_t>(reader.frameCount()), frameSchedule(run).frames);
    EXPECT_GE(reader.frameCount(), 11u);
    analyses.push_back(readRunAnalysis(dir / "analysis.h5"));
    const auto& a = analyses.back();
    EXPECT_EQ(a.weightedBulk.size(), reader.frameCount());
    // A bed settled from a random mix starts well mixed.
    EXPECT_LT(a.weightedBulk.front(), 0.15) << run.label;
  }

  // Slow (rolling, Fr = 1.8e-3): small beads gather in the core and the bed segregates; its
  // surface stands near the paper's dynamic repose angle (33.5 degrees at 2 rpm).
  const RunAnalysis* slow = findRun(analyses, 4, 1);
  const RunAnalysis* fast = findRun(analyses, 56, 1);
  ASSERT_NE(slow, nullptr);
  ASSERT_NE(fast, nullptr);
  // The regime is measured from the frames (regime_measure.h), so it may disagree with the
  // paper's (4 rpm rolling, 56 rpm cataracting); the measures must exist and order as physics
  // says: more beads in flight at the faster speed.
  for (const RunAnalysis* a : {slow, fast}) {
    EXPECT_NE(a->summary.regime, "unknown");
    EXPECT_TRUE(std::isfinite(a->summary.airborneFraction));
    EXPECT_TRUE(std::isfinite(a->summary.surfaceBend_deg));
  }
  EXPECT_GT(fast->summary.airborneFraction, slow->summary.airborneFraction);
  EXPECT_GT(slow->summary.radialSegregation, 0.3);
  EXPECT_GT(slow->summary.weightedLaceyBulk, 0.2);
  EXPECT_GT(slow->summary.reposeAngle_deg, 25.0);
  EXPECT_LT(slow->summary.reposeAngle_deg, 42.0);
  // Fast (cataracting): the core is gone, the bed is far better mixed than at 4 rpm.
  EXPECT_LT(fast->summary.radialSegregation, 0.2);
  EXPECT_LT(fast->summary.weightedLaceyBulk, 0.7 * slow->summary.weightedLaceyBulk);

  // The tables and the figure set.
  const std::string summary = slurp(out / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 5);  // header + 4 runs
  const std::string cases = slurp(out / "cases.csv");
  // A column per matrix key after `case`, then the case's numbers.
  EXPECT_EQ(cases.rfind("case,drum.paper_rpm,fill.volume_ratio,paper_rpm,volume_ratio,froude,regime,regime_runs,runs,"
                        "quantity,mean,", 0),
            0u)
      << cases.substr(0, 200);
  EXPECT_EQ(summary.rfind("run_label,run_id,case,drum.paper_rpm,fill.volume_ratio,replicate,paper_rpm,", 0), 0u)
      << summary.substr(0, 200);
  EXPECT_NE(cases.find(",radial_segregation,"), std::string::npos);
  const std::string comparison = slurp(out / "paper_comparison.md");
  checkVerdicts(comparison);
  EXPECT_NE(comparison.find("Image analysis validation"), std::string::npos);
  // The figure set: every figure of the registry applies to ci.yaml (two speeds, two volume
  // ratios) but those against other matrix keys and the sensitivity tornado (it has neither),
  // and each of its files is drawn and listed in index.html.
  const fs::path figs = out / "figures";
  const std::vector<FigureListing> listed = listFigureSet(spec, out);
  std::set<std::string> kindsListed;
  for (const FigureListing& f : listed) kindsListed.insert(f.kind);
  for (const std::string& kind : figureKinds())
    EXPECT_EQ(kindsListed.count(kind), kind == "<quantity>_vs_<key>.png" || kind == "sensitivity_tornado.png" ? 0u : 1u)
        << kind;
  EXPECT_GE(listed.size(), 19u);  // 16 figures, Figs. 10 and 15(c) at both speeds
  const std::string index = slurp(figs / "index.html");
  for (const FigureListing& f : listed) {
    EXPECT_TRUE(fs::exists(figs / f.file)) << f.file;
    if (fs::exists(figs / f.file)) {
      EXPECT_GT(fs::file_size(figs / f.file), 10000u) << f.file;
    }
    EXPECT_NE(index.find(std::string("src=\"") + f.file + "\""), std::string::npos) << f.file;
  }
  // The names the registry forms from ci.yaml's speeds (4 and 56 rpm).
  for (const char* f : {"fig10_velocity_4rpm.png", "fig10_velocity_56rpm.png",
                        "fig14_volume_ratios_56rpm.png", "fig15c_granular_temperature_56rpm.png"})
    EXPECT_TRUE(std::any_of(listed.begin(), listed.end(), [&](auto& l) { return l.file == f; })) << f;
  for (const char* f : {"index.html", ".done"}) EXPECT_TRUE(fs::exists(figs / f)) << f;
  checkCaptions(index, comparison, *slow, *fast);
  // The logs of the whole study: no VTK complaint, and speeds written for people.
  const std::string log = slurp(out.string() + ".make.log");
  EXPECT_EQ(log.find("Attempted to paint"), std::string::npos);
  EXPECT_EQ(log.find("vtkOpenGL"), std::string::npos);
  EXPECT_EQ(log.find("10.32795"), std::string::npos) << "the 4 rpm run's speed to 17 digits";
  EXPECT_NE(log.find("10.33 rpm (paper 4 rpm"), std::string::npos);

  // index.html in a browser 1280 px wide: every image loads, nothing reaches past the window.
  const drumseg::study::testing::BrowserCheck browser = drumseg::study::testing::checkInBrowser(
      figs / "index.html", 1280, fs::path(DRUMSEG_BINARY_DIR) / "e2e_ci_browser");
  if (!browser.installed) {
    std::cout << "[ NOTE     ] index.html browser check skipped: " << browser.why << "\n";
  } else {
    EXPECT_TRUE(browser.ran) << browser.why;
    EXPECT_EQ(browser.images, static_cast<int>(listed.size()));
    EXPECT_EQ(browser.problems, "") << browser.problems;
  }

  // make again: everything is up to date, nothing reruns.
  const std::string again = cat({"make --no-print-directory -q -f ", q(out / "study.mk"), " outputs"});
  EXPECT_EQ(std::system(again.c_str()), 0);
}
