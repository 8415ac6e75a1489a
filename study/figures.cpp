#include "study/figures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "render/animation.h"
#include "render/chart.h"
#include "render/context.h"
#include "render/fieldmap.h"
#include "render/gallery.h"
#include "render/image_io.h"
#include "render/snapshot.h"
#include "study/analysis/cases.h"
#include "study/analysis/report.h"
#include "study/analyze.h"
#include "study/imaging/validation.h"
#include "study/plan.h"
#include "study/run_file.h"
#include "study/runner.h"
#include "study/text_file.h"

namespace drumseg::study {
namespace fs = std::filesystem;
namespace an = drumseg::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, const char* f = "%.3g") {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// "1", "1/2", "1/3", else the number.
std::string ratioText(double r) {
  if (std::fabs(r - 1.0) < 1e-6) return "1";
  if (r < 1.0 && r > 0.0) {
    const double inv = 1.0 / r;
    if (std::fabs(inv - std::round(inv)) < 1e-6) return "1/" + fmt(std::round(inv), "%.0f");
  }
  return fmt(r);
}

bool same(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

struct RunEntry {
  const RunSpec* spec = nullptr;
  fs::path dir;
  bool analysed = false;
  RunAnalysis a;
  std::string problem;  // why there is no analysis
  double paperRpm() const { return spec->paperRpm > 0 ? spec->paperRpm : spec->sim.drum.rpm; }
  double ratio() const { return spec->fill.volumeRatio; }
  fs::path runH5() const { return dir / "run.h5"; }
};

// Bead arrays of one frame, kept alive while a scene refers to them.
struct Beads {
  std::vector<double> x, y, z, r;
  std::vector<std::uint8_t> species;
  render::Beads view() const { return {x, y, r, species, z}; }
};

Beads loadBeads(const RunFileReader& reader, std::size_t frame, double sliceHalfWidth_m = -1) {
  FrameState s;
  reader.readFrame(frame, s);
  Beads b;
  for (std::size_t p = 0; p < s.size(); ++p) {
    const Eigen::Vector3d& q = s.position[p];
    if (sliceHalfWidth_m > 0 && std::fabs(q.z()) > sliceHalfWidth_m) continue;
    b.x.push_back(q.x());
    b.y.push_back(q.y());
    // A slice is seen face-on: no bead of it may hide behind another of the slice.
    b.z.push_back(sliceHalfWidth_m > 0 ? 0.0 : q.z());
    b.r.push_back(s.radius_m[p]);
    b.species.push_back(s.species[p] == Species::Small ? 1 : 0);
  }
  return b;
}

render::Rgb paletteColour(std::size_t k) {
  return render::kSeriesPalette[k % render::kSeriesPaletteSize];
}

std::string rpmText(double rpm) { return fmt(rpm, "%g") + " rpm"; }

// Where each run stands, as `drumseg status` says; none where the folder is not planned.
std::map<std::string, RunState> runStates(const StudySpec& study, const fs::path& outDir) {
  std::map<std::string, RunState> states;
  try {
    for (const RunState& st : studyStatus(study, outDir)) states[st.id] = st;
  } catch (const StudyError&) {
  }
  return states;
}

// "mean +/- half-width of the 95 % interval" (the bare mean for one run).
std::string meanAndInterval(const an::Interval& i, const char* f, double scale = 1.0) {
  if (i.n == 0) return "-";
  std::string t = fmt(scale * i.value, f);
  if (std::isfinite(i.low) && std::isfinite(i.high)) t += " +/- " + fmt(scale * 0.5 * (i.high - i.low), f);
  return t;
}

// index.html's run table: one row per case, the replicates' mean and 95 % interval.
render::SummaryTable caseTable(const StudySpec& study, const std::vector<an::CaseSummary>& cases,
                               const std::vector<const RunEntry*>& done, const std::vector<RunEntry>& runs) {
  render::SummaryTable table;
  table.caption = "Cases of study " + study.name +
                  ": mean +/- half-width of the 95 % interval over the replicates (cases.csv; "
                  "each run in summary.csv)";
  table.header = {"speed (rpm)", "volume ratio", "runs", "beads", "bed fill / packing", "Froude",
                  "regime (runs)", "repose angle (deg)", "M bulk", "M surface", "M grid spread",
                  "petals", "radial core index", "active layer (mm)", "steady from (rev)"};
  for (const auto& c : cases) {
    double beads = 0, fill = 0, packing = 0, gridSpread = 0;
    int n = 0;
    for (auto* e : done)
      if (e->spec->caseLabel == c.caseLabel) {
        beads += static_cast<double>(e->a.particles);
        fill += e->a.fillFraction;
        packing += e->a.packingFraction;
        gridSpread = std::max(gridSpread, e->a.summary.weightedLaceyBulkGridSpread);
        ++n;
      }
    const an::Interval& steady = c["steady_state_revolutions"];
    table.rows.push_back(
        {fmt(c.rpm, "%g"), ratioText(c.volumeRatio), std::to_string(c.runs.size()), fmt(beads / n, "%.0f"),
         fmt(fill / n, "%.3f") + " / " + fmt(packing / n, "%.3f"), fmt(c.froude),
         c.regime + " (" + std::to_string(c.regimeVotes) + "/" + std::to_string(c.runs.size()) + ")",
         meanAndInterval(c["repose_angle_deg"], "%.1f"), meanAndInterval(c["weighted_lacey_bulk_grid_mean"], "%.3f"),
         meanAndInterval(c["weighted_lacey_surface_grid_mean"], "%.3f"), fmt(gridSpread, "%.3f"),
         meanAndInterval(c["petals"], "%.1f"), meanAndInterval(c["radial_segregation"], "%.2f"),
         meanAndInterval(c["active_layer_thickness_m"], "%.1f", 1000.0),
         meanAndInterval(steady, "%.2f") + (steady.n < static_cast<int>(c.runs.size())
                                               ? " (" + std::to_string(c.runs.size() - steady.n) + " without)"
                                               : "")});
  }
  for (const auto& e : runs)
    if (!e.analysed)
      table.rows.push_back({fmt(e.paperRpm(), "%g"), ratioText(e.ratio()), "-", "-", "-", "-", e.spec->label + ": " + e.problem,
                            "-", "-", "-", "-", "-", "-", "-", "-"});
  return table;
}

}  // namespace

FigureSetResult makeFigureSet(const StudySpec& study, const fs::path& outDir, std::ostream& log) {
  FigureSetResult result;
  const fs::path figDir = outDir / "figures";
  fs::create_directories(figDir);

  // Collect the runs and their analyses.
  const std::map<std::string, RunState> states = runStates(study, outDir);
  std::vector<RunEntry> runs;
  for (const RunSpec& spec : study.runs) {
    RunEntry e;
    e.spec = &spec;
    e.dir = runDirectory(outDir, spec.id);
    const fs::path ah5 = e.dir / "analysis.h5";
    if (fs::exists(ah5)) {
      try {
        e.a = readRunAnalysis(ah5);
        e.a.summary.caseLabel = spec.caseLabel;  // the study knows the case, the run file not
        e.a.summary.replicate = spec.replicate;
        e.analysed = true;
      } catch (const std::exception& ex) {
        e.problem = std::string("analysis.h5 unreadable: ") + ex.what();
      }
    } else if (fs::exists(e.runH5())) {
      e.problem = "not analysed yet";
    } else {
      // The run's own account: failed (from `failed`, or from its status when a full disk left
      // no room for that marker), stopped, or not finished.
      const auto st = states.find(spec.id);
      const std::string state = st == states.end() ? "" : st->second.state;
      e.problem = state == "failed"    ? "run failed: " + st->second.detail
                  : state == "stopped" ? "run stopped (" + st->second.detail + ")"
                                       : "run not finished";
    }
    if (e.analysed) ++result.runsAnalysed;
    else ++result.runsMissing;
    runs.push_back(std::move(e));
  }
  std::vector<const RunEntry*> done;
  for (const auto& e : runs)
    if (e.analysed) done.push_back(&e);
  // Figures of single runs show one replicate per case: the first one analysed.
  std::vector<const RunEntry*> shown;
  std::set<std::string> casesShown;
  for (auto* e : done)
    if (casesShown.insert(e->spec->caseLabel).second) shown.push_back(e);
  std::vector<an::RunSummary> summaries;
  for (auto* e : done) summaries.push_back(e->a.summary);
  const std::vector<an::CaseSummary> cases = an::summariseCases(summaries);
  const int replicates = study.runs.empty() ? 1 : study.runs.front().run.replicates;
  const std::string replicateNote =
      replicates > 1 ? "; figures of single runs show the first replicate of " + std::to_string(replicates)
                     : "";
  auto byRatio = [&](double ratio) {
    std::vector<const RunEntry*> v;
    for (auto* e : shown)
      if (same(e->ratio(), ratio)) v.push_back(e);
    std::sort(v.begin(), v.end(),
              [](auto* a, auto* b) { return a->paperRpm() < b->paperRpm(); });
    return v;
  };
  std::vector<double> ratios;
  for (auto* e : done)
    if (std::none_of(ratios.begin(), ratios.end(), [&](double r) { return same(r, e->ratio()); }))
      ratios.push_back(e->ratio());
  std::sort(ratios.rbegin(), ratios.rend());  // 1, 1/2, 1/3
  // The reference ratio of Figs. 5-12: 1 when present, else the largest.
  const double refRatio = ratios.empty() ? 1.0 : ratios.front();
  const std::vector<const RunEntry*> ref = byRatio(refRatio);
  const double drumR = study.runs.empty() ? 0.1 : study.runs.front().sim.drum.radius_m;
  const bool froudeScaled =
      !study.runs.empty() && study.runs.front().froudeReferenceRadius_m > 0 &&
      !same(study.runs.front().froudeReferenceRadius_m, drumR);
  const std::string speedNote =
      froudeScaled ? " Speeds are the paper's (its R = " +
                         fmt(study.runs.front().froudeReferenceRadius_m * 1000, "%g") +
                         " mm drum); this drum (R = " + fmt(drumR * 1000, "%g") +
                         " mm) turns at the speed with the same Froude number Fr = R omega^2/g."
                   : "";
  const std::string senseNote = " The drum turns counter-clockwise as seen through the front plate.";

  std::vector<render::FigureEntry> entries;
  render::OffscreenContext ctx(1920, 1200);
  auto figure = [&](const std::string& file, const std::string& caption,
                    const std::function<void(const fs::path&)>& draw) {
    try {
      draw(figDir / file);
      entries.push_back({file, caption});
      result.written.push_back(file);
      log << "figures: " << file << "\n";
    } catch (const std::exception& ex) {
      result.problems.push_back(file + ": " + ex.what());
      log << "figures: " << file << " not made: " << ex.what() << "\n";
    }
  };
  auto sceneOf = [&](const RunEntry& e, const Beads& b, double revolution,
                     const std::string& view) {
    render::SnapshotScene s;
    s.beads = b.view();
    s.drumRadius_m = e.a.radius_m;
    s.labels.rpm = e.paperRpm();
    s.labels.volumeRatio = ratioText(e.ratio());
    s.labels.revolution = revolution;
    s.labels.view = view;
    return s;
  };
  const render::SnapshotStyle snapStyle;

  // Fig. 5: the sun pattern at the slowest speed.
  if (!ref.empty()) {
    const RunEntry& e = *ref.front();
    figure("fig05_sun_pattern.png",
           "Fig. 5: sun pattern at " + rpmText(e.paperRpm()) + ", volume ratio " +
               ratioText(e.ratio()) + ", end of the run, front plate; " +
               std::to_string(e.a.summary.petals) +
               " petals counted (paper: seven after ten revolutions)." + speedNote + senseNote,
           [&](const fs::path& p) {
             RunFileReader reader(e.runH5().string());
             const std::size_t last = reader.frameCount() - 1;
             Beads b = loadBeads(reader, last);
             render::SnapshotScene s = sceneOf(e, b, reader.frameRevolutions(last), "front plate");
             s.labels.title = "Sun pattern: " + snapshotTitle(s.labels) + ", " +
                              std::to_string(e.a.summary.petals) + " petals";
             render::writeSnapshot(ctx, s, snapStyle, p);
           });
  }

  // Fig. 6 (steady states by speed) and the bulk view behind it.
  auto speedPanels = [&](const std::vector<const RunEntry*>& list, double slice,
                         const std::string& view, const std::string& title, const fs::path& p,
                         int columns) {
    std::vector<Beads> beads;
    std::vector<double> revs;
    beads.reserve(list.size());
    for (auto* e : list) {
      RunFileReader reader(e->runH5().string());
      const std::size_t last = reader.frameCount() - 1;
      beads.push_back(loadBeads(reader, last, slice));
      revs.push_back(reader.frameRevolutions(last));
    }
    std::vector<render::SnapshotScene> scenes;
    for (std::size_t k = 0; k < list.size(); ++k)
      scenes.push_back(sceneOf(*list[k], beads[k], revs[k], view));
    render::PanelLayout layout;
    layout.columns = std::min<int>(columns, static_cast<int>(scenes.size()));
    layout.title = title;
    render::writeSnapshotPanels(ctx, scenes, layout, snapStyle, p);
  };
  if (!ref.empty()) {
    figure("fig06_steady_states.png",
           "Fig. 6: final states at volume ratio " + ratioText(refRatio) +
               " for every speed, front plate (what the camera sees)." + speedNote + senseNote,
           [&](const fs::path& p) {
             speedPanels(ref, -1, "front plate",
                         "Final states by speed, volume ratio " + ratioText(refRatio), p, 4);
           });
    const double slice = 0.5e-3 * 2.0;  // |z| < 1 mm
    figure("fig06_bulk_midplane.png",
           "Bulk view behind Fig. 6: the mid-plane slice |z| < 1 mm of the same final states, "
           "what the front plate hides.",
           [&](const fs::path& p) {
             speedPanels(ref, slice, "bulk: mid-plane |z| < 1 mm",
                         "Mid-plane slices by speed, volume ratio " + ratioText(refRatio), p, 4);
           });
  }

  // Fig. 7: the reverse-segregation sequence at the fastest speed.
  if (!ref.empty()) {
    const RunEntry& e = *ref.back();
    figure("fig07_reverse_segregation.png",
           "Fig. 7: evolution at " + rpmText(e.paperRpm()) + ", volume ratio " +
               ratioText(e.ratio()) + ", front plate, from the settled bed to the end of the run"
               "; radial core index at the end " + fmt(e.a.summary.radialSegregation, "%.2f") +
               " (< 0: small beads at the periphery, reverse segregation)." + speedNote,
           [&](const fs::path& p) {
             RunFileReader reader(e.runH5().string());
             const std::size_t frames = reader.frameCount();
             const std::size_t shown = std::min<std::size_t>(6, frames);
             std::vector<Beads> beads;
             std::vector<double> revs;
             for (std::size_t k = 0; k < shown; ++k) {
               const std::size_t f = shown > 1 ? k * (frames - 1) / (shown - 1) : 0;
               beads.push_back(loadBeads(reader, f));
               revs.push_back(reader.frameRevolutions(f));
             }
             std::vector<render::SnapshotScene> scenes;
             for (std::size_t k = 0; k < shown; ++k)
               scenes.push_back(sceneOf(e, beads[k], revs[k], "front plate"));
             render::PanelLayout layout;
             layout.columns = 3;
             layout.title = "Evolution at " + rpmText(e.paperRpm()) + ", volume ratio " +
                            ratioText(e.ratio());
             render::writeSnapshotPanels(ctx, scenes, layout, snapStyle, p);
           });
  }

  // Fig. 14: one cataracting speed at every volume ratio (56 rpm when present).
  {
    std::map<double, std::vector<const RunEntry*>> byRpm;
    for (auto* e : shown) byRpm[e->paperRpm()].push_back(e);
    double pick = kNaN;
    for (auto& [rpm, list] : byRpm)
      if (list.size() >= 2 && (std::isnan(pick) || std::fabs(rpm - 56) < std::fabs(pick - 56)))
        pick = rpm;
    if (std::isfinite(pick)) {
      auto list = byRpm[pick];
      std::sort(list.begin(), list.end(),
                [](auto* a, auto* b) { return a->ratio() > b->ratio(); });
      figure("fig14_volume_ratios_" + fmt(pick, "%g") + "rpm.png",
             "Fig. 14: final states at " + rpmText(pick) +
                 " for each volume ratio, front plate." + speedNote,
             [&](const fs::path& p) {
               speedPanels(list, -1, "front plate", "Final states at " + rpmText(pick) +
                                                        " by volume ratio", p, 3);
             });
    }
  }

  // Figs. 10 and 15: velocity fields and granular-temperature maps.
  auto vectorGrid = [](const an::VelocityField& f) {
    render::CellGrid g;
    g.nx = f.nx;
    g.ny = f.ny;
    g.x0_m = f.x0_m;
    g.y0_m = f.y0_m;
    g.dx_m = g.dy_m = f.cellSize_m;
    return g;
  };
  for (auto* e : ref) {
    const std::string tag = fmt(e->paperRpm(), "%g") + "rpm";
    const an::VelocityField& f = e->a.field;
    if (f.nx == 0 || f.frames == 0) continue;
    figure("fig10_velocity_" + tag + ".png",
           "Fig. 10/15(a,b): time-averaged velocity field at " + rpmText(e->paperRpm()) +
               ", volume ratio " + ratioText(e->ratio()) + ", over the last " +
               std::to_string(f.frames) + " frames (all beads), arrows scaled to speed." +
               senseNote,
           [&](const fs::path& p) {
             render::VectorField vf{vectorGrid(f), f.vx_mps, f.vy_mps};
             render::FieldMapScene scene;
             scene.drumRadius_m = e->a.radius_m;
             scene.vectors = &vf;
             scene.title = "Mean velocity, " + rpmText(e->paperRpm()) + ", ratio " +
                           ratioText(e->ratio());
             render::writeFieldMap(ctx, scene, render::FieldMapStyle{}, p);
           });
    figure("fig15c_granular_temperature_" + tag + ".png",
           "Fig. 15(c): granular temperature T = <|v - <v>|^2>/3 at " + rpmText(e->paperRpm()) +
               ", volume ratio " + ratioText(e->ratio()) +
               " (log colour scale; white cells hold too few samples).",
           [&](const fs::path& p) {
             render::ScalarField sf{vectorGrid(f), f.temperature_m2ps2};
             render::FieldMapScene scene;
             scene.drumRadius_m = e->a.radius_m;
             scene.scalar = &sf;
             scene.scalarStyle.title = "granular temperature (m^2/s^2)";
             scene.scalarStyle.logScale = true;
             scene.title = "Granular temperature, " + rpmText(e->paperRpm()) + ", ratio " +
                           ratioText(e->ratio());
             render::writeFieldMap(ctx, scene, render::FieldMapStyle{}, p);
           });
  }

  // Photo-like renders through the paper's image analysis: validation and Fig. 8's symbols.
  auto photoOptionsFor = [&](const RunEntry& e) {
    imaging::PhotoValidationOptions o;
    // The paper's scale: 200 mm drum over ~1152 px of a 1200 px frame, 5.76 px/mm.
    // Keeping the scale keeps the paper's spot areas (16 px big, 4 px small) and thresholds.
    const int h = std::max(120, static_cast<int>(std::lround(e.a.radius_m * 12000.0)));
    o.photo.height_px = h;
    o.photo.width_px = (h * 8) / 5;
    o.mixing.drumRadius_m = e.a.radius_m;
    o.mixing.bigDiameter_m = 0.5 * (e.spec->sim.big.dMin_m + e.spec->sim.big.dMax_m);
    o.mixing.smallDiameter_m = 0.5 * (e.spec->sim.small.dMin_m + e.spec->sim.small.dMax_m);
    o.mixing.grid.cellSize_m = e.spec->analysisNumber("cell_size_m");
    o.mixing.grid.minOccupancy = e.spec->analysisNumber("min_occupancy");
    o.surface.tolerance_m = e.spec->analysisNumber("surface_tolerance_m");
    return o;
  };
  auto frameArrays = [](const RunFileReader& reader, std::size_t frame,
                        std::vector<Eigen::Vector3d>& pos, std::vector<double>& d,
                        std::vector<std::uint8_t>& small) {
    FrameState s;
    reader.readFrame(frame, s);
    pos = s.position;
    d.resize(s.size());
    small.resize(s.size());
    for (std::size_t p = 0; p < s.size(); ++p) {
      d[p] = 2.0 * s.radius_m[p];
      small[p] = s.species[p] == Species::Small ? 1 : 0;
    }
  };
  std::string validationText;
  if (!ref.empty()) {
    const RunEntry& e = *ref.front();
    figure("photo_validation.png",
           "Image analysis (paper section 3) on a photo-like render of the final state at " +
               rpmText(e.paperRpm()) + ": big beads ringed cyan, small red, front beads not "
               "recognised marked yellow, the 19 random 150x150 px sub-images framed white (analysed at "
           "the paper's 5.76 px/mm, shown enlarged).",
           [&](const fs::path& p) {
             RunFileReader reader(e.runH5().string());
             std::vector<Eigen::Vector3d> pos;
             std::vector<double> d;
             std::vector<std::uint8_t> small;
             frameArrays(reader, reader.frameCount() - 1, pos, d, small);
             const auto v = imaging::validatePhotoMethod(pos, d, small, e.a.radius_m,
                                                         e.a.length_m, photoOptionsFor(e));
             render::writePng(render::enlarged(imaging::validationFigure(v), 1200), p);
             render::writePng(render::enlarged(v.photo, 1200), figDir / "photo_like_render.png");
             const auto& w = v.whole;
             const auto& s = v.subImageTotals;
             // The sub-image column is empty when the picture is too small for 150 px windows.
             const bool subs = v.subImagesUsed > 0;
             auto sub = [&](const std::string& text) { return subs ? text : std::string("-"); };
             auto pct = [](double fraction) { return fmt(100 * fraction, "%.2f") + "%"; };
             auto counts = [](int a, int b) { return std::to_string(a) + " -> " + std::to_string(b); };
             std::ostringstream t;
             t << "## Image analysis validation (paper section 3)\n\n"
               << "Photo-like render of the final state at " << rpmText(e.paperRpm())
               << ", volume ratio " << ratioText(e.ratio()) << ", " << v.photo.width << "x"
               << v.photo.height << " px (the paper's 5.76 px/mm), threshold "
               << v.spotsUsed.threshold << ", big from " << v.spotsUsed.bigMinArea_px
               << " px. True counts are the beads the camera sees (front within 0.35 mm of the "
                  "plate); the index is compared with the particle-based surface index (beads "
                  "touching the plate) and with the same index of the visible beads.\n\n"
               << "| quantity | paper | drumseg (whole picture) | drumseg (" << v.subImagesUsed
               << " sub-images of " << v.subImageSize_px << " px) |\n|---|---|---|---|\n"
               << "| big beads: true -> detected | 1540 -> 1547 | "
               << counts(w.trueBig, w.detectedBig) << " | "
               << sub(counts(s.trueBig, s.detectedBig)) << " |\n"
               << "| small beads: true -> detected | 5234 -> 5271 | "
               << counts(w.trueSmall, w.detectedSmall) << " | "
               << sub(counts(s.trueSmall, s.detectedSmall)) << " |\n"
               << "| big count rate | 99.55% | " << pct(w.bigCountRate()) << " | "
               << sub(pct(s.bigCountRate())) << " |\n"
               << "| small count rate | 99.29% | " << pct(w.smallCountRate()) << " | "
               << sub(pct(s.smallCountRate())) << " |\n"
               << "| big recognised (matched, right class) | - | " << pct(w.bigRecognition())
               << " | " << sub(pct(s.bigRecognition())) << " |\n"
               << "| small recognised (matched, right class) | - | "
               << pct(w.smallRecognition()) << " | " << sub(pct(s.smallRecognition())) << " |\n"
               << "| small-concentration error | 1.74% | " << pct(v.smallConcentrationError)
               << " | " << sub(pct(v.subImageMeanConcentrationError) + " (mean)") << " |\n"
               << "| mixing-index error | 0.87% | " << pct(v.indexRelativeError) << " (M image "
               << fmt(v.imageIndex.weightedLacey, "%.4f") << " vs surface "
               << fmt(v.surfaceIndex.weightedLacey, "%.4f") << "); vs visible beads "
               << pct(v.visibleIndexError / std::max(1e-12, v.visibleIndex.weightedLacey))
               << " | - |\n\n";
             validationText = t.str();
           });
  }

  // Charts.
  auto indexPanel = [&](const RunEntry& e, bool withImage) {
    an::RunSummary s = e.a.summary;
    render::ChartPanel panel;
    panel.title = rpmText(e.paperRpm()) + ", ratio " + ratioText(e.ratio()) + " (" + s.regime + ")";
    panel.x.title = "revolutions";
    panel.y.title = "weighted Lacey index M";
    panel.y.min = 0;
    // The index rises from the mixed bed: the lower right of the panel stays clear.
    panel.legendCorner = render::ChartPanel::LegendCorner::BottomRight;
    render::Series bulk("bulk (all beads)", e.a.revolutions, e.a.weightedBulk);
    bulk.colour = paletteColour(0);
    render::Series surf("surface (front layer)", e.a.revolutions, e.a.weightedSurface);
    surf.colour = paletteColour(0);
    surf.dashed = true;
    panel.series = {bulk, surf};
    if (withImage) {
      // Image analysis of photo-like renders of some frames, as the paper's experimental points.
      RunFileReader reader(e.runH5().string());
      const std::size_t frames = reader.frameCount();
      const std::size_t points = std::min<std::size_t>(8, frames);
      render::Series img("image analysis of renders", {}, {});
      img.colour = paletteColour(1);
      img.line = false;
      img.markers = true;
      auto opts = photoOptionsFor(e);
      opts.subImages = 0;
      for (std::size_t k = 0; k < points; ++k) {
        const std::size_t f = points > 1 ? k * (frames - 1) / (points - 1) : 0;
        std::vector<Eigen::Vector3d> pos;
        std::vector<double> d;
        std::vector<std::uint8_t> small;
        frameArrays(reader, f, pos, d, small);
        try {
          const auto v = imaging::validatePhotoMethod(pos, d, small, e.a.radius_m, e.a.length_m,
                                                      opts);
          img.x.push_back(reader.frameRevolutions(f));
          img.y.push_back(v.imageIndex.weightedLacey);
        } catch (const std::exception&) {
          // A frame without front beads of both species has no image index.
        }
      }
      if (!img.x.empty()) panel.series.push_back(img);
    }
    return panel;
  };
  if (!ref.empty()) {
    figure("fig08_index_vs_revolutions.png",
           "Fig. 8: weighted Lacey index M (eq. 8; 0 = mixed) against revolutions at volume "
           "ratio " + ratioText(refRatio) + ", one panel per speed: bulk solid, front-plate "
           "surface dashed, symbols: the paper's image analysis applied to photo-like renders "
           "of our frames (the paper's symbols are experiments)." + speedNote,
           [&](const fs::path& p) {
             std::vector<render::ChartPanel> panels;
             for (auto* e : ref) panels.push_back(indexPanel(*e, true));
             render::ChartLayout layout;
             layout.columns = std::min<int>(3, static_cast<int>(panels.size()));
             layout.panelWidth_px = 760;
             layout.panelHeight_px = 520;
             layout.title = "Mixing index against revolutions, volume ratio " +
                            ratioText(refRatio);
             render::writeChartGrid(ctx, panels, layout, p);
           });
  }
  auto allSpeedsPanel = [&](const std::vector<const RunEntry*>& list, const std::string& title) {
    render::ChartPanel panel;
    panel.title = title;
    panel.x.title = "revolutions";
    panel.y.title = "weighted Lacey index M (bulk)";
    panel.y.min = 0;
    // A line per speed over the whole plot: the legend beside it hides none.
    panel.legendCorner = render::ChartPanel::LegendCorner::OutsideRight;
    for (std::size_t k = 0; k < list.size(); ++k) {
      // The case's replicates frame by frame (same schedule): their mean, the band their range.
      const std::vector<double>& x = list[k]->a.revolutions;
      render::Series s(rpmText(list[k]->paperRpm()), x, std::vector<double>(x.size(), 0.0));
      s.low.assign(x.size(), kNaN);
      s.high.assign(x.size(), kNaN);
      std::vector<int> count(x.size(), 0);
      for (auto* e : done) {
        if (e->spec->caseLabel != list[k]->spec->caseLabel) continue;
        for (std::size_t i = 0; i < x.size() && i < e->a.weightedBulk.size(); ++i) {
          const double m = e->a.weightedBulk[i];
          s.y[i] += m;
          ++count[i];
          s.low[i] = std::isnan(s.low[i]) ? m : std::min(s.low[i], m);
          s.high[i] = std::isnan(s.high[i]) ? m : std::max(s.high[i], m);
        }
      }
      for (std::size_t i = 0; i < x.size(); ++i) s.y[i] = count[i] ? s.y[i] / count[i] : kNaN;
      if (replicates <= 1) s.low.clear(), s.high.clear();
      s.colour = paletteColour(k);
      panel.series.push_back(s);
    }
    return panel;
  };
  const std::string curveNote =
      replicates > 1 ? " Lines: the mean over the " + std::to_string(replicates) +
                           " replicates of each case; bands: their range, frame by frame."
                     : "";
  if (!ref.empty()) {
    figure("fig09_all_speeds.png",
           "Fig. 9: bulk mixing index against revolutions for every speed, volume ratio " +
               ratioText(refRatio) + "." + curveNote + speedNote,
           [&](const fs::path& p) {
             render::writeChart(ctx,
                                allSpeedsPanel(ref, "All speeds, volume ratio " +
                                                        ratioText(refRatio)),
                                1200, 800, p);
           });
  }
  {
    std::vector<render::ChartPanel> panels;
    std::string which;
    for (double r : ratios) {
      if (same(r, refRatio)) continue;
      panels.push_back(allSpeedsPanel(byRatio(r), "Volume ratio " + ratioText(r)));
      which += (which.empty() ? "" : " and ") + ratioText(r);
    }
    if (!panels.empty())
      figure("fig13_volume_ratios.png",
             "Fig. 13: bulk mixing index against revolutions at volume ratios " + which +
                 ", a line per speed." + curveNote + speedNote,
             [&](const fs::path& p) {
               render::ChartLayout layout;
               layout.columns = static_cast<int>(panels.size());
               layout.panelWidth_px = 900;
               layout.panelHeight_px = 650;
               render::writeChartGrid(ctx, panels, layout, p);
             });
  }
  auto profileChart = [&](bool temperature) {
    render::ChartPanel panel;
    panel.title = temperature ? "Granular temperature along the centre line"
                              : "Velocity along the surface, on the centre line";
    panel.x.title = temperature ? "granular temperature (m^2/s^2)"
                                : "velocity along the free surface (m/s)";
    panel.y.title = "distance from the drum centre along the surface normal (mm)";
    panel.legendCorner = render::ChartPanel::LegendCorner::BottomRight;
    std::size_t k = 0;
    for (auto* e : ref) {
      const auto& p = e->a.profile;
      if (p.s_m.empty() || p.frames == 0) continue;
      std::vector<double> x = temperature ? p.temperature_m2ps2 : p.alongSurface_mps;
      std::vector<double> y;
      for (double s_m : p.s_m) y.push_back(1000.0 * s_m);
      render::Series s(rpmText(e->paperRpm()), x, y);
      s.colour = paletteColour(k++);
      s.markers = true;
      panel.series.push_back(s);
    }
    if (temperature) panel.x.logScale = false;
    return panel;
  };
  if (!ref.empty()) {
    figure("fig11_velocity_profiles.png",
           "Fig. 11: time-averaged velocity along the free surface (negative: down the slope) "
           "on the line through the drum centre normal to the surface, in a band " +
               fmt(0.01 * 100, "%g") + " cm wide, volume ratio " + ratioText(refRatio) +
               "; the zero crossing below the surface is the base of the active layer.",
           [&](const fs::path& p) { render::writeChart(ctx, profileChart(false), 1200, 800, p); });
    figure("fig12_granular_temperature.png",
           "Fig. 12: granular temperature on the same centre line, volume ratio " +
               ratioText(refRatio) + ".",
           [&](const fs::path& p) { render::writeChart(ctx, profileChart(true), 1200, 800, p); });
  }
  // A quantity against speed, a line per volume ratio through the case means, the band their
  // 95 % interval over the replicates (cases.csv).
  auto againstRpm = [&](const std::string& yTitle, const std::string& quantity,
                        const std::string& surfaceQuantity) {
    render::ChartPanel panel;
    panel.x.title = "drum speed (rpm" + std::string(froudeScaled ? ", paper drum)" : ")");
    panel.x.logScale = true;
    panel.y.title = yTitle;
    const bool surfaceToo = !surfaceQuantity.empty();
    std::size_t k = 0;
    for (double r : ratios) {
      std::vector<const an::CaseSummary*> list;
      for (const auto& c : cases)
        if (same(c.volumeRatio, r)) list.push_back(&c);
      std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return a->rpm < b->rpm; });
      auto series = [&](const std::string& q, const std::string& label, bool dashed) {
        render::Series s(label, {}, {});
        for (auto* c : list) {
          const an::Interval& i = (*c)[q];
          s.x.push_back(c->rpm);
          s.y.push_back(i.value);
          s.low.push_back(i.low);
          s.high.push_back(i.high);
        }
        s.colour = paletteColour(k);
        s.dashed = dashed;
        s.markers = true;
        if (dashed) s.low.clear(), s.high.clear();  // one band per ratio: the bulk's
        return s;
      };
      panel.series.push_back(series(quantity, (surfaceToo ? "bulk, ratio " : "ratio ") + ratioText(r), false));
      if (surfaceToo) panel.series.push_back(series(surfaceQuantity, "surface, ratio " + ratioText(r), true));
      ++k;
    }
    return panel;
  };
  const std::string bandNote =
      replicates > 1 ? " Symbols: case means over the replicates; bands: their 95 % t interval (cases.csv)."
                     : " One run per case: no interval.";
  if (!done.empty()) {
    figure("repose_angle_vs_rpm.png",
           "Dynamic angle of repose (steady-state mean of the line fit over the central 60% of "
           "the free surface) against speed; the paper gives 33.5 degrees (simulation) and 34.5 "
           "(experiment) at 2 rpm, shown as black and grey symbols." + bandNote + speedNote,
           [&](const fs::path& p) {
             auto panel = againstRpm("dynamic angle of repose (degrees)", "repose_angle_deg", "");
             panel.title = "Dynamic angle of repose";
             auto paperPoint = [](const char* label, double angle_deg, std::uint8_t grey) {
               render::Series s(label, {2.0}, {angle_deg});
               s.colour = render::Rgb{grey, grey, grey};
               s.line = false;
               s.markers = true;
               s.markerSize_px = 12;
               return s;
             };
             panel.series.push_back(paperPoint("paper simulation, 2 rpm", 33.5, 0));
             panel.series.push_back(paperPoint("paper experiment, 2 rpm", 34.5, 120));
             panel.legendCorner = render::ChartPanel::LegendCorner::TopLeft;
             render::writeChart(ctx, panel, 1200, 800, p);
           });
    figure("final_index_vs_rpm.png",
           "Steady-state weighted Lacey index (averaged over the grid offsets) against speed for "
           "each volume ratio: bulk solid, surface dashed (paper: segregation falls with speed in "
           "the rolling and cascading regimes and rises again in cataracting)." + bandNote + speedNote,
           [&](const fs::path& p) {
             auto panel = againstRpm("steady-state weighted Lacey index M (grid mean)",
                                     "weighted_lacey_bulk_grid_mean", "weighted_lacey_surface_grid_mean");
             panel.title = "Final mixing index";
             panel.y.min = 0;
             render::writeChart(ctx, panel, 1200, 800, p);
           });
    figure("radial_segregation_vs_rpm.png",
           "Radial core-segregation index against speed (+1: small beads all in the core, -1: "
           "all at the periphery, reverse segregation; 0: no radial order)." + bandNote,
           [&](const fs::path& p) {
             auto panel = againstRpm("radial core-segregation index", "radial_segregation", "");
             panel.title = "Core (> 0) and reverse (< 0) segregation";
             panel.y.min = -1;
             panel.y.max = 1;
             render::writeChart(ctx, panel, 1200, 800, p);
           });
  }
  if (!ref.empty()) {
    figure("radial_profiles.png",
           "Small-bead volume fraction against radius, steady-state mean, volume ratio " +
               ratioText(refRatio) + ", a line per speed.",
           [&](const fs::path& p) {
             render::ChartPanel panel;
             panel.title = "Small-bead fraction against radius";
             panel.x.title = "radius r / R";
             panel.y.title = "small-bead volume fraction";
             std::size_t k = 0;
             for (auto* e : ref) {
               std::vector<double> x;
               for (std::size_t b = 0; b < e->a.radial.rInner_m.size(); ++b)
                 x.push_back(0.5 * (e->a.radial.rInner_m[b] + e->a.radial.rOuter_m[b]) /
                             e->a.radius_m);
               render::Series s(rpmText(e->paperRpm()), x, e->a.radial.smallFraction);
               s.colour = paletteColour(k++);
               s.markers = true;
               panel.series.push_back(s);
             }
             panel.legendCorner = render::ChartPanel::LegendCorner::BottomLeft;
             render::writeChart(ctx, panel, 1200, 800, p);
           });
  }

  // Tables: summary.csv, cases.csv and paper_comparison.md.
  {
    std::ostringstream s;
    an::writeSummaryCsv(s, summaries);
    writeTextAtomic(outDir / "summary.csv", s.str());
    std::ostringstream c;
    an::writeCasesCsv(c, cases);
    writeTextAtomic(outDir / "cases.csv", c.str());
  }
  {
    std::ostringstream m;
    m << "# " << study.name << ": drumseg beside the paper\n\n";
    if (froudeScaled) m << speedNote.substr(1) << "\n\n";
    an::writePaperComparison(m, summaries);
    m << "\n" << validationText;
    if (result.runsMissing > 0) {
      m << "## Runs without results\n\n";
      for (const auto& e : runs)
        if (!e.analysed) m << "- " << e.spec->label << " (" << e.spec->id << "): " << e.problem << "\n";
      m << "\n";
    }
    writeTextAtomic(outDir / "paper_comparison.md", m.str());
  }

  // index.html with the summary table and the findings.
  render::SummaryTable table = caseTable(study, cases, done, runs);
  render::SummaryTable findings;
  findings.caption = "The paper's findings, judged from these runs (rules in paper_comparison.md)";
  findings.header = {"finding", "verdict", "evidence"};
  for (const auto& f : an::paperFindings(summaries))
    findings.rows.push_back({f.claim, f.verdict, f.evidence});
  std::vector<render::SummaryTable> tables = {table, findings};
  render::writeFigureIndex(figDir / "index.html",
                           "drumseg: " + study.name + " (" + std::to_string(result.runsAnalysed) +
                               " of " + std::to_string(runs.size()) + " runs" + replicateNote + ")",
                           entries, tables);
  for (const auto& p : result.problems) log << "figures: problem: " << p << "\n";
  return result;
}

int figuresCommand(const std::vector<std::string>& args) {
  std::string studyPath, out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
    else if (!args[i].empty() && args[i][0] == '-')
      throw std::invalid_argument("unknown option " + args[i]);
    else studyPath = args[i];
  }
  if (studyPath.empty()) {
    std::cerr << "usage: drumseg figures STUDY.yaml [--out DIR]\n";
    return 2;
  }
  const StudySpec study = loadStudy(studyPath);
  if (out.empty()) out = "out/" + fs::path(studyPath).stem().string();
  const FigureSetResult r = makeFigureSet(study, out, std::cout);
  std::cout << "figures: " << r.written.size() << " figures in " << (fs::path(out) / "figures")
            << " from " << r.runsAnalysed << " runs";
  if (r.runsMissing) std::cout << " (" << r.runsMissing << " runs without results)";
  std::cout << "\n";
  // Touch the make target only when the set is complete, so make retries what is missing.
  if (r.runsMissing == 0 && r.problems.empty())
    writeTextAtomic(fs::path(out) / "figures" / ".done", "");
  return r.problems.empty() ? 0 : 1;
}

int animateCommand(const std::vector<std::string>& args) {
  std::string run, out;
  double fps = 10;
  std::size_t every = 1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) out = args[++i];
    else if (args[i] == "--fps" && i + 1 < args.size()) fps = std::stod(args[++i]);
    else if (args[i] == "--every" && i + 1 < args.size()) every = std::stoul(args[++i]);
    else if (!args[i].empty() && args[i][0] == '-')
      throw std::invalid_argument("unknown option " + args[i]);
    else run = args[i];
  }
  if (run.empty() || every == 0) {
    std::cerr << "usage: drumseg animate RUN.h5 [--out DIR] [--fps N] [--every K]\n";
    return 2;
  }
  RunFileReader reader(run);
  const RunMeta& meta = reader.meta();
  render::AnimationOptions opt;
  opt.folder = out.empty() ? fs::path(run).parent_path() / "animation" : fs::path(out);
  opt.framesPerSecond = fps;
  const std::size_t frames = (reader.frameCount() + every - 1) / every;
  render::OffscreenContext ctx(1280, 800);
  render::SnapshotStyle style;
  style.width_px = 1280;
  style.height_px = 800;
  const auto res = render::writeAnimation(
      frames,
      [&](std::size_t k, const fs::path& path) {
        const std::size_t f = k * every;
        Beads b = loadBeads(reader, f);
        render::SnapshotScene s;
        s.beads = b.view();
        s.drumRadius_m = meta.radius_m;
        s.labels.rpm = meta.paperRpm > 0 ? meta.paperRpm : meta.rpm;
        s.labels.volumeRatio = ratioText(meta.volumeRatio);
        s.labels.revolution = reader.frameRevolutions(f);
        render::writeSnapshot(ctx, s, style, path);
        std::cout << "\ranimate: frame " << (k + 1) << "/" << frames << std::flush;
      },
      opt);
  std::cout << "\nanimate: " << res.frames.size() << " PNGs in " << opt.folder;
  if (res.mp4) std::cout << ", " << *res.mp4;
  else std::cout << " (no MP4: " << res.mp4Note << ")";
  std::cout << "\n";
  return 0;
}

}  // namespace drumseg::study
