// Particle snapshots of the figure set: Fig. 5 (sun pattern), Fig. 6 (final states by speed, and
// the mid-plane view behind it), Fig. 7 (reverse segregation over a run), Fig. 14 (final states
// by volume ratio).
#include <algorithm>
#include <cmath>
#include <map>

#include "render/snapshot.h"
#include "study/figures/figure_set.h"

namespace drumseg::study::figures {
namespace fs = std::filesystem;

namespace {

render::SnapshotScene sceneOf(const RunEntry& e, const Beads& b, double revolution,
                              const std::string& view) {
  render::SnapshotScene s;
  s.beads = b.view();
  s.drumRadius_m = e.a.radius_m;
  s.labels.rpm = e.paperRpm();
  s.labels.volumeRatio = ratioText(e.ratio());
  s.labels.revolution = revolution;
  s.labels.view = view;
  return s;
}

// The last frames of the runs in `list` in panels, `columns` a row at the most; with slice > 0
// only the beads with |z| < slice.
void speedPanels(render::OffscreenContext& gl, const std::vector<const RunEntry*>& list,
                 double slice, const std::string& view, const std::string& title,
                 const fs::path& p, int columns) {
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
  render::writeSnapshotPanels(gl, scenes, layout, render::SnapshotStyle{}, p);
}

}  // namespace

std::vector<FigureFile> sunPattern(FigureContext& c) {
  const RunEntry* e = c.ref.front();
  const int petals = e->a.summary.petals;
  return {{"fig05_sun_pattern.png",
           "Fig. 5: sun pattern at " + rpmText(e->paperRpm()) + ", volume ratio " +
               ratioText(e->ratio()) + ", end of the run, front plate; " + std::to_string(petals) +
               " petals counted (paper: seven after ten revolutions)." + c.speedNote + c.senseNote,
           [e, petals](render::OffscreenContext& gl, const fs::path& p) {
             RunFileReader reader(e->runH5().string());
             const std::size_t last = reader.frameCount() - 1;
             Beads b = loadBeads(reader, last);
             render::SnapshotScene s = sceneOf(*e, b, reader.frameRevolutions(last), "front plate");
             s.labels.title = "Sun pattern: " + snapshotTitle(s.labels) + ", " +
                              std::to_string(petals) + " petals";
             render::writeSnapshot(gl, s, render::SnapshotStyle{}, p);
           }}};
}

std::vector<FigureFile> steadyStates(FigureContext& c) {
  const std::string ratio = ratioText(c.refRatio);
  return {{"fig06_steady_states.png",
           "Fig. 6: final states at volume ratio " + ratio +
               " for every speed, front plate (what the camera sees)." + c.speedNote + c.senseNote,
           [&c, ratio](render::OffscreenContext& gl, const fs::path& p) {
             speedPanels(gl, c.ref, -1, "front plate", "Final states by speed, volume ratio " + ratio,
                         p, 4);
           }}};
}

std::vector<FigureFile> bulkMidplane(FigureContext& c) {
  const std::string ratio = ratioText(c.refRatio);
  const double slice = 0.5e-3 * 2.0;  // |z| < 1 mm
  return {{"fig06_bulk_midplane.png",
           "Bulk view behind Fig. 6: the mid-plane slice |z| < 1 mm of the same final states, "
           "what the front plate hides.",
           [&c, ratio, slice](render::OffscreenContext& gl, const fs::path& p) {
             speedPanels(gl, c.ref, slice, "bulk: mid-plane |z| < 1 mm",
                         "Mid-plane slices by speed, volume ratio " + ratio, p, 4);
           }}};
}

std::vector<FigureFile> reverseSegregation(FigureContext& c) {
  const RunEntry* e = c.ref.back();
  return {{"fig07_reverse_segregation.png",
           "Fig. 7: evolution at " + rpmText(e->paperRpm()) + ", volume ratio " +
               ratioText(e->ratio()) + ", front plate, from the settled bed to the end of the run"
               "; radial core index at the end " + fmt(e->a.summary.radialSegregation, "%.2f") +
               " (< 0: small beads at the periphery, reverse segregation)." + c.speedNote,
           [e](render::OffscreenContext& gl, const fs::path& p) {
             RunFileReader reader(e->runH5().string());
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
               scenes.push_back(sceneOf(*e, beads[k], revs[k], "front plate"));
             render::PanelLayout layout;
             layout.columns = 3;
             layout.title = "Evolution at " + rpmText(e->paperRpm()) + ", volume ratio " +
                            ratioText(e->ratio());
             render::writeSnapshotPanels(gl, scenes, layout, render::SnapshotStyle{}, p);
           }}};
}

double volumeRatioSpeed(const FigureContext& c) {
  std::map<double, int> ratiosAt;  // shown runs (one per case) by speed
  for (auto* e : c.shown) ++ratiosAt[e->paperRpm()];
  double pick = kNaN;
  for (auto& [rpm, n] : ratiosAt)
    if (n >= 2 && (std::isnan(pick) || std::fabs(rpm - 56) < std::fabs(pick - 56))) pick = rpm;
  return pick;
}

std::vector<FigureFile> volumeRatioStates(FigureContext& c) {
  const double pick = volumeRatioSpeed(c);
  std::vector<const RunEntry*> list;
  for (auto* e : c.shown)
    if (e->paperRpm() == pick) list.push_back(e);
  std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return a->ratio() > b->ratio(); });
  return {{"fig14_volume_ratios_" + fmt(pick, "%g") + "rpm.png",
           "Fig. 14: final states at " + rpmText(pick) + " for each volume ratio, front plate." +
               c.speedNote,
           [list, pick](render::OffscreenContext& gl, const fs::path& p) {
             speedPanels(gl, list, -1, "front plate",
                         "Final states at " + rpmText(pick) + " by volume ratio", p, 3);
           }}};
}

}  // namespace drumseg::study::figures
