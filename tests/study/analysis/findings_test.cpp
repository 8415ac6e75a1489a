// The paper's findings judged from synthetic case tables: each finding reproduced, contradicted
// and not resolved, with replicates and with one run per case (each run's window error), and the
// per-case statistics of cases.csv.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "study/analysis/cases.h"
#include "study/analysis/regime.h"
#include "study/analysis/report.h"

namespace drumseg::analysis {
namespace {

const double kRpms[] = {2, 4, 8, 16, 32, 56, 80};
const double kRatios[] = {1.0, 0.5, 1.0 / 3.0};

std::string paperRegime(double rpm) {
  return rpm == 2 ? "slumping" : rpm == 4 ? "rolling" : rpm <= 32 ? "cascading" : "cataracting";
}

// What a study of every case shows, as functions of (rpm, ratio); `noise` is added to M, the
// radial index and the steady state as -noise, 0, +noise over the three replicates.
struct Truth {
  // The same state of mixing reads M in proportion to sqrt(abar (1 - abar)) (its value for a
  // fully segregated bed): 2 sqrt(abar (1 - abar)) is 1 at ratio 1 and 0.87 at ratio 1/3.
  double flowM(double rpm, double ratio) const {
    const double abar = ratio / (1 + ratio);
    return (0.36 - 0.06 * std::log2(rpm)) * (1 + ratioEffect * ratio) * 2 * std::sqrt(abar * (1 - abar));
  }
  double cataractM(double ratio) const { return cataractSlope > 0 ? 0.02 + cataractSlope * ratio : 0.14 + cataractSlope * ratio; }
  double ratioEffect = 0.02;   // flowing: relative change of M per unit ratio
  double cataractSlope = 0.12; // dM / d(ratio) when cataracting
  double cataractRise = 0.03;  // M(80) - M(56): segregation rises again past the critical speed
  double speedSign = -1;       // flowing: M falls (-1) or rises (+1) with rpm
  double radial80 = -0.3, radial56 = 0.2;
  double steadyCataracting = 1.8, steadyFlowing = 0.6;
  double noiseM = 0.005, noiseRadial = 0.01, noiseSteady = 0.05;
  double windowSE = 0.001;  // each run's batch-means error of M and of the radial index
  double temperatureExponent = 1.5;  // flowing: T ~ rpm^exponent (+ noise on ln T)
  double noiseLnT = 0.02;
  double shearExponent = 0.1;   // flowing: shear rate ~ rpm^exponent (+ noise on its log)
  double noiseLnShear = 0.02;
  double steadyFlowingExponent = 0;  // flowing: onset (rev) ~ rpm^exponent
  double impinging80 = 0.04, impinging56 = 0.002;  // impinging share of the bed, ratio 1
  double impingingFlowing = 0.0;                   // what the rule reads where no curtain lands
  double noiseImpinging = 0.002;
  int replicates = 3;
};

std::vector<RunSummary> study(const Truth& t) {
  std::vector<RunSummary> runs;
  for (double rpm : kRpms)
    for (double ratio : kRatios)
      for (int k = 0; k < t.replicates; ++k) {
        const double d = t.replicates == 1 ? 0 : k - 1;  // -1, 0, +1
        RunSummary r;
        r.caseLabel = "paper_rpm=" + std::to_string(rpm) + " volume_ratio=" + std::to_string(ratio);
        r.run = r.caseLabel + " replicate=" + std::to_string(k + 1);
        r.replicate = k + 1;
        r.paperRpm = rpm;
        r.volumeRatio = ratio;
        r.smallVolumeFraction = ratio / (1 + ratio);
        r.froude = froudeNumber(0.1, rpm);
        r.regime = paperRegime(rpm);
        const bool cataracting = r.regime == "cataracting";
        const double flowingRpm = t.speedSign < 0 ? rpm : 128.0 / rpm;  // mirrored: M rises with rpm
        const double m = cataracting ? t.cataractM(ratio) + (rpm == 80 ? t.cataractRise : 0) : t.flowM(flowingRpm, ratio);
        r.weightedLaceyBulkGridMean = m + d * t.noiseM;
        r.weightedLaceyBulk = r.weightedLaceyBulkGridMean;
        r.weightedLaceyBulkGridSpread = 0.01;
        r.radialSegregation = (rpm == 80 ? t.radial80 : rpm == 56 ? t.radial56 : 0.5) + d * t.noiseRadial;
        r.weightedLaceyBulkGridMeanSE = r.radialSegregationSE = t.windowSE;
        r.activeLayerTemperature_m2ps2 = 1e-4 * std::pow(rpm, t.temperatureExponent) * std::exp(d * t.noiseLnT);
        r.impingingAreaFraction =
            std::max(0.0, (rpm == 80 ? t.impinging80 : rpm == 56 ? t.impinging56 : t.impingingFlowing) +
                                 d * t.noiseImpinging);
        r.activeLayerShearRate_1ps = 20 * std::pow(rpm, t.shearExponent) * std::exp(d * t.noiseLnShear);
        r.steadyStateOnsetRevolutions =
            (cataracting ? t.steadyCataracting : t.steadyFlowing * std::pow(rpm / 8, t.steadyFlowingExponent)) +
            d * t.noiseSteady;
        r.steadyStateOnset_s = r.steadyStateOnsetRevolutions * 60 / rpm;
        r.runRevolutions = 2.5;
        r.runTime_s = 2.5 * 60 / rpm;
        r.reposeAngle_deg = 30 + d * 0.5;
        r.petals = 5 + static_cast<int>(d);
        runs.push_back(r);
      }
  return runs;
}

std::vector<std::string> verdicts(const std::vector<RunSummary>& runs) {
  std::vector<std::string> v;
  for (const Finding& f : paperFindings(runs)) v.push_back(f.verdict);
  return v;
}

std::string evidenceOf(const std::vector<RunSummary>& runs, std::size_t finding) {
  return paperFindings(runs).at(finding).evidence;
}

TEST(Findings, PaperLikeReplicatesReproduceEveryFinding) {
  const auto runs = study(Truth{});
  const auto v = verdicts(runs);
  ASSERT_EQ(v.size(), 11u);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], "reproduced") << i << ": " << evidenceOf(runs, i);
  // The evidence carries the interval and says how it was made.
  EXPECT_NE(evidenceOf(runs, 1).find("radial core index -0.300 ["), std::string::npos) << evidenceOf(runs, 1);
  EXPECT_NE(evidenceOf(runs, 1).find("95 % t intervals over the replicates"), std::string::npos);
}

TEST(Findings, OppositeEffectsAreContradicted) {
  Truth t;
  t.speedSign = +1;          // M rises with rpm when rolling/cascading
  t.radial80 = 0.3;          // a small core at 80 rpm
  t.radial56 = -0.2;         // reverse at 56 rpm
  t.cataractSlope = -0.12;   // M rises as the ratio falls when cataracting
  t.ratioEffect = 1.0;       // M(ratio 1) = 1.5 M(ratio 1/3) when flowing: far outside 25 %
  t.steadyCataracting = 0.3;
  t.steadyFlowing = 1.5;
  t.temperatureExponent = -1.0;  // the layer cools as the drum turns faster
  t.cataractRise = -0.03;        // the fall with speed goes on past 56 rpm
  t.shearExponent = 1.2;         // a layer sheared in proportion to the speed
  t.steadyFlowingExponent = 2;   // onsets (rev) from 0.375 at 4 rpm to 24 at 32 rpm
  t.impinging80 = 0.002;         // the collision zone at 56 rpm instead
  t.impinging56 = 0.04;
  const auto runs = study(t);
  const auto v = verdicts(runs);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], "contradicted") << i << ": " << evidenceOf(runs, i);
}

TEST(Findings, EffectsInsideTheReplicateNoiseAreNotResolved) {
  Truth t;
  t.noiseM = 0.3;
  t.noiseRadial = 0.5;
  t.noiseSteady = 5.0;  // the 54 runs pooled per regime group resolve less than this
  t.temperatureExponent = 0.01;
  t.noiseLnT = 3.0;
  t.cataractRise = 0.0;
  t.noiseLnShear = 3.0;
  t.noiseImpinging = 0.05;
  const auto runs = study(t);
  const auto v = verdicts(runs);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i], "not resolved") << i << ": " << evidenceOf(runs, i);
}

// One bed per case: each run's own window error, never a sigma from another drum; the steady
// state's onset has none, so that finding needs replicates.
TEST(Findings, OneBedIsJudgedWithItsOwnWindowError) {
  Truth t;
  t.replicates = 1;
  const auto runs = study(t);
  const auto tiny = verdicts(runs);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(tiny[i], "reproduced") << i << ": " << evidenceOf(runs, i);
  EXPECT_EQ(tiny[5], "not resolved (1 bed)") << evidenceOf(runs, 5);
  EXPECT_EQ(tiny[6], "not resolved (1 bed)") << evidenceOf(runs, 6);  // a run's T has no window error
  t.windowSE = 10;
  for (const auto& v : verdicts(study(t))) EXPECT_EQ(v, "not resolved (1 bed)");
  t.windowSE = std::nan("");  // a run too short for two batches: no interval at all
  for (const auto& v : verdicts(study(t))) EXPECT_EQ(v, "not resolved (1 bed)");
  t.windowSE = 0.001;
  const Finding f = paperFindings(runs).at(1);
  // 1.96 sigma around the single value.
  EXPECT_NE(f.evidence.find("radial core index -0.300 [-0.302, -0.298] over 1 run, at the fill 0.000: change -0.300 "
                            "[-0.302, -0.298]"),
            std::string::npos)
      << f.evidence;
  EXPECT_NE(f.evidence.find("1 bed per case: 95 % normal intervals with each run's batch-means standard error"),
            std::string::npos)
      << f.evidence;
  t.radial80 = 0.3;
  EXPECT_EQ(verdicts(study(t)).at(1), "contradicted");
}

// The reduced study's 56 rpm beds: a reverse index the fill already had (packing against the
// wall) is no effect of the drum, and a change that a random deal of the same positions also
// reads is no segregation.
TEST(Findings, TheRadialFindingsAreJudgedAgainstTheFillAndTheControl) {
  auto runs = study(Truth{});
  for (auto& r : runs)
    if (r.paperRpm == 56) {
      r.fillRadialSegregation = r.radialSegregation + 0.001;  // 56 rpm: the fill's own offset
      r.radialSegregation -= 0.3;                            // reads reverse, moved 0.3 from a core
    }
  EXPECT_EQ(verdicts(runs).at(2), "contradicted") << evidenceOf(runs, 2);
  for (auto& r : runs)
    if (r.paperRpm == 56) r.fillRadialSegregation = r.radialSegregation;  // the change is 0: nothing moved
  EXPECT_EQ(verdicts(runs).at(2), "not resolved") << evidenceOf(runs, 2);
  auto reverse = study(Truth{});
  for (auto& r : reverse)
    if (r.paperRpm == 80) {
      r.fillRadialSegregation = 0.0;
      r.shuffledRadialMean = r.radialSegregation;  // -0.3, as a random deal of the frame reads
    }
  EXPECT_EQ(verdicts(reverse).at(1), "not resolved") << evidenceOf(reverse, 1);
  EXPECT_NE(evidenceOf(reverse, 1).find("final minus the shuffled-label control 0.000 ["), std::string::npos)
      << evidenceOf(reverse, 1);
}

// "Little influence of the volume ratio" compares M / sqrt(abar (1 - abar)): at ratio 1 a bed
// reads sqrt(1/4) / sqrt(3/16) = 1.15 times the M of ratio 1/3 for the same state of mixing.
// Here M(1) = 0.8 M(1/3): inside +/- 25 % of M, but M / Mmax(1) = 0.69 M / Mmax(1/3), outside.
TEST(Findings, TheVolumeRatioIsComparedByMOverItsMaximum) {
  Truth t;
  t.ratioEffect = -0.4;  // M / Mmax: (1 - 0.4) / (1 - 0.4 / 3) = 0.69 from ratio 1/3 to 1
  const auto runs = study(t);
  EXPECT_EQ(verdicts(runs).at(4), "contradicted") << evidenceOf(runs, 4);
  EXPECT_NE(evidenceOf(runs, 4).find("4 rpm: M/Mmax(1) - M/Mmax(0.333) = -0."), std::string::npos)
      << evidenceOf(runs, 4);
}

// The impinging area is a share of cells that a rule picks: where no curtain lands (rolling and
// cascading) it must read less, or the 80 rpm share says nothing.
TEST(Findings, TheImpingingAreaIsJudgedAgainstTheFlowingControl) {
  Truth t;
  EXPECT_EQ(verdicts(study(t)).at(10), "reproduced");
  t.impingingFlowing = 0.04;  // as much as at 80 rpm
  const auto runs = study(t);
  EXPECT_EQ(verdicts(runs).at(10), "not resolved") << evidenceOf(runs, 10);
  EXPECT_NE(evidenceOf(runs, 10).find("control (rolling/cascading runs of ratio 1, 12 runs) 0.0400 ["), std::string::npos)
      << evidenceOf(runs, 10);
}

TEST(Findings, RunsWithoutASteadyStateAreListedAndBlockReproduced) {
  auto runs = study(Truth{});
  for (auto& r : runs)
    if (r.paperRpm == 80 && r.replicate == 2) r.steadyStateOnsetRevolutions = r.steadyStateOnset_s = std::nan("");
  const Finding f = paperFindings(runs).at(5);
  EXPECT_EQ(f.verdict, "not resolved");
  EXPECT_NE(f.evidence.find("none within 2.5 rev = 1.88 s"), std::string::npos) << f.evidence;
  EXPECT_NE(f.evidence.find("cataracting 1.80 rev"), std::string::npos) << f.evidence;
  EXPECT_NE(f.evidence.find("mean of 15 of 18 runs"), std::string::npos) << f.evidence;
}

TEST(Findings, MissingRunsAreNotTested) {
  auto runs = study(Truth{});
  runs.erase(std::remove_if(runs.begin(), runs.end(), [](const RunSummary& r) { return r.paperRpm != 2; }), runs.end());
  for (const auto& v : verdicts(runs)) EXPECT_EQ(v, "not tested");
  // A regime group that is empty says what the speeds measured instead.
  const std::string ev = paperFindings(runs).at(3).evidence;
  EXPECT_NE(ev.find("no speed has 2 cataracting volume ratios; measured regimes: 2 rpm slumping in 9 of 9 runs;"),
            std::string::npos) << ev;
}

TEST(Findings, ComparisonShowsIntervalsAndTheMeasuredRegimeBesideThePapers) {
  auto runs = study(Truth{});
  for (auto& r : runs)
    if (r.paperRpm == 2 && r.replicate == 3) r.regime = "rolling";
  std::ostringstream md;
  writePaperComparison(md, runs);
  const std::string s = md.str();
  // Repose angles 29.5, 30, 30.5 at 2 rpm ratio 1: 30.0 +/- 4.30265 * 0.5 / sqrt 3.
  EXPECT_NE(s.find("| dynamic repose angle, 2 rpm, ratio 1 (deg) | 30.0 [28.8, 31.2] (3 runs) | 33.5 | 34.5 |"),
            std::string::npos) << s;
  EXPECT_NE(s.find("| 2 | 0.000447 | slumping in 6 of 9 runs, rolling in 3 of 9 runs | slumping | yes | slumping or rolling |"), std::string::npos) << s;
  EXPECT_NE(s.find("| 56 | 0.351 | cataracting in 9 of 9 runs | cataracting | yes | cataracting |"), std::string::npos) << s;
  EXPECT_NE(s.find("Pooled standard deviation between the replicates of a case: M 0.0050"), std::string::npos) << s;
}

TEST(Cases, ReplicatesAreGroupedWithTheirMeanAndInterval) {
  const auto runs = study(Truth{});
  const auto cases = summariseCases(runs);
  ASSERT_EQ(cases.size(), 21u);
  const CaseSummary& c = cases.front();  // 2 rpm, ratio 1
  EXPECT_EQ(c.runs.size(), 3u);
  EXPECT_EQ(c.regime, "slumping");
  EXPECT_EQ(c.regimeRuns, 3);
  const Interval& a = c["repose_angle_deg"];
  EXPECT_DOUBLE_EQ(a.value, 30.0);
  EXPECT_NEAR(a.high - a.value, 4.30265273 * 0.5 / std::sqrt(3.0), 1e-7);
  const Interval& p = c["petals"];  // 4, 5, 6: bootstrap of the mean
  EXPECT_DOUBLE_EQ(p.value, 5.0);
  EXPECT_GE(p.low, 4.0);
  EXPECT_LE(p.high, 6.0);
  EXPECT_NEAR(pooledSd(cases, "weighted_lacey_bulk_grid_mean"), 0.005, 1e-12);
  EXPECT_THROW(c["no_such"], std::invalid_argument);
  std::ostringstream csv;
  writeCasesCsv(csv, cases);
  const std::string text = csv.str();
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            1 + cases.size() * caseQuantities().size());
  EXPECT_NE(text.find(",petals,5,1,3,"), std::string::npos);
  EXPECT_NE(text.find(",bootstrap95\n"), std::string::npos);
  EXPECT_NE(text.find(",repose_angle_deg,30,0.5,3,28.7"), std::string::npos) << text.substr(0, 600);
}

}  // namespace
}  // namespace drumseg::analysis

namespace drumseg::analysis {
namespace {

// A friction sweep at one speed and ratio: two cases the findings cannot tell apart. Was: judged
// "M(1) - M(1)" as if they were two volume ratios, and called it reproduced.
TEST(Findings, CasesDifferingInAnotherKeyAreNotJudgedAsRatios) {
  std::vector<RunSummary> runs;
  for (const char* label : {"paper_rpm=4 friction_particle=0.2", "paper_rpm=4 friction_particle=0.6"})
    for (int k = 1; k <= 3; ++k) {
      RunSummary r;
      r.run = std::string(label) + " replicate=" + std::to_string(k);
      r.caseLabel = label;
      r.replicate = k;
      r.paperRpm = 4;
      r.volumeRatio = 1;
      r.regime = "rolling";
      r.weightedLaceyBulkGridMean = r.weightedLaceySurfaceGridMean = 0.3 + 0.01 * k;
      runs.push_back(r);
    }
  const std::vector<Finding> f = paperFindings(runs);
  ASSERT_EQ(f.size(), 11u);
  for (const Finding& x : f) {
    EXPECT_EQ(x.verdict, "not tested") << x.claim;
    EXPECT_NE(x.evidence.find("paper_rpm=4 friction_particle=0.2 and paper_rpm=4 friction_particle=0.6"),
              std::string::npos)
        << x.evidence;
  }
}

}  // namespace
}  // namespace drumseg::analysis

namespace drumseg::analysis {
namespace {

// M rising with speed at one volume ratio with t = 2.5 (13 df): resolved at 95 % (t > 2.16) but
// not at Holm's 98.3 % for three ratios (t > 2.88). Alone it contradicts the paper's trend; beside
// two ratios that reproduce it, it is one of three tests and does not.
TEST(Findings, OneContradictionAmongSeveralGroupsMustPassHolm) {
  auto runsAt = [](const std::vector<double>& ratios) {
    std::vector<RunSummary> runs;
    for (double ratio : ratios)
      for (double rpm : {2.0, 4.0, 8.0, 16.0, 32.0})
        for (int k = 0; k < 3; ++k) {
          RunSummary r;
          r.caseLabel = "paper_rpm=" + std::to_string(rpm) + " volume_ratio=" + std::to_string(ratio);
          r.run = r.caseLabel + " replicate=" + std::to_string(k + 1);
          r.replicate = k + 1;
          r.paperRpm = rpm;
          r.volumeRatio = ratio;
          r.smallVolumeFraction = ratio / (1 + ratio);
          r.regime = "rolling";
          const double rising = 0.5776 * 0.02;  // slope / SE = 2.5 with residuals of +/- 0.02
          r.weightedLaceyBulkGridMean = ratio == 1 ? 0.2 + rising * std::log(rpm) + (k - 1) * 0.02
                                                   : 0.4 - 0.05 * std::log(rpm) + (k - 1) * 0.002;
          runs.push_back(r);
        }
    return runs;
  };
  const std::vector<RunSummary> alone = runsAt({1.0});
  EXPECT_EQ(paperFindings(alone).at(0).verdict, "contradicted") << paperFindings(alone).at(0).evidence;
  const std::vector<RunSummary> three = runsAt({1.0 / 3, 0.5, 1.0});
  const Finding f = paperFindings(three).at(0);
  EXPECT_EQ(f.verdict, "not resolved") << f.evidence;
  EXPECT_NE(f.evidence.find("a contradiction must hold at the Holm level of 3 groups (98.33 % intervals)"),
            std::string::npos)
      << f.evidence;
}

}  // namespace
}  // namespace drumseg::analysis

namespace drumseg::analysis {
namespace {

// The paper-like study at two levels of another axis (particle friction): the findings compare
// speeds and ratios within one level, the first, and give the other level's verdicts beside it.
TEST(Findings, AnotherAxisIsJudgedLevelByLevel) {
  auto atFriction = [](std::vector<RunSummary> runs, const std::string& mu) {
    for (RunSummary& r : runs) {
      r.caseLabel += " friction_particle=" + mu;
      r.point = {{"drum.paper_rpm", std::to_string(r.paperRpm)},
                 {"fill.volume_ratio", std::to_string(r.volumeRatio)},
                 {"material.friction_particle", mu}};
    }
    return runs;
  };
  Truth rising;
  rising.speedSign = +1;  // at the second level M rises with the speed: the trend contradicted
  std::vector<RunSummary> runs = atFriction(study(Truth{}), "0.4");
  const std::vector<RunSummary> second = atFriction(study(rising), "0.6");
  runs.insert(runs.end(), second.begin(), second.end());
  const std::vector<Finding> f = paperFindings(runs);
  ASSERT_EQ(f.size(), 11u);
  // The base level alone is the paper-like study: every finding as there.
  const std::vector<std::string> alone = verdicts(study(Truth{}));
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].verdict, alone[i]) << i << ": " << f[i].evidence;
    EXPECT_EQ(f[i].evidence.rfind("judged within friction_particle=0.4 (the first level", 0), 0u)
        << f[i].evidence;
  }
  EXPECT_NE(f[0].evidence.find("The other levels, each judged alone by the same rule: "
                               "friction_particle=0.6: contradicted"),
            std::string::npos)
      << f[0].evidence;
  // Without the other axis the verdicts stay what they were.
  EXPECT_EQ(verdicts(study(Truth{})), alone);
}

}  // namespace
}  // namespace drumseg::analysis
