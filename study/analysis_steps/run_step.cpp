// The run itself, as attributes of analysis.h5's root: the analysis settings, the drum, the bed
// and the steady-state window.
#include <cmath>

#include "study/analysis_steps/step.h"

namespace drumseg::study::analysis_steps {
namespace {

class RunStep : public AnalysisStep {
 public:
  void begin(const AnalysisContext& ctx, RunAnalysis& out) override {
    const RunMeta& m = ctx.meta();
    out.radius_m = m.radius_m;
    out.length_m = m.length_m;
    out.rpm = m.rpm;
    out.paperRpm = std::isfinite(m.paperRpm) && m.paperRpm > 0 ? m.paperRpm : m.rpm;
    out.volumeRatio = m.volumeRatio;
    out.particles = ctx.particles;
    out.fillFraction = m.achievedFillFraction;
    out.packingFraction = m.achievedPackingFraction;
    out.revolutions = ctx.revolutions;
    out.time_s = ctx.time_s;
    out.steadyFirstFrame = ctx.steadyFirstFrame;
  }

  void write(const AnalysisContext& ctx, const RunAnalysis& out, hid_t root) const override {
    const AnalysisSettings& s = ctx.settings;
    h5::setAttribute(root, "source", ctx.runH5.filename().string());
    h5::setAttribute(root, "cell_size_m", s.grid.cellSize_m);
    h5::setAttribute(root, "min_occupancy", s.grid.minOccupancy);
    h5::setAttribute(root, "surface_rule", s.surfaceRule);
    h5::setAttribute(root, "surface_tolerance_m", s.surfaceTolerance_m);
    h5::setAttribute(root, "steady_state_revolutions", s.steadyStateRevolutions);
    h5::setAttribute(root, "repose_bin_width_m", ctx.repose.binWidth_m);
    h5::setAttribute(root, "repose_central_fraction", ctx.repose.centralFraction);
    h5::setAttribute(root, "field_cell_size_m", ctx.fieldCellSize_m);
    h5::setAttribute(root, "equivalent_small_diameter_m", ctx.smallDiameter_m);
    h5::setAttribute(root, "radius_m", out.radius_m);
    h5::setAttribute(root, "length_m", out.length_m);
    h5::setAttribute(root, "rpm", out.rpm);
    h5::setAttribute(root, "paper_rpm", out.paperRpm);
    h5::setAttribute(root, "volume_ratio", out.volumeRatio);
    h5::setAttribute(root, "particles", static_cast<std::int64_t>(out.particles));
    h5::setAttribute(root, "bed_fill_fraction", out.fillFraction);
    h5::setAttribute(root, "bed_packing_fraction", out.packingFraction);
    h5::setAttribute(root, "steady_first_frame", static_cast<std::int64_t>(out.steadyFirstFrame));
    h5::setAttribute(root, "grid_offsets", static_cast<std::int64_t>(out.gridOffsets));
  }

  void read(hid_t root, RunAnalysis& out) const override {
    out.radius_m = h5::readDoubleAttribute(root, "radius_m");
    out.length_m = h5::readDoubleAttribute(root, "length_m");
    out.rpm = h5::readDoubleAttribute(root, "rpm");
    out.paperRpm = h5::readDoubleAttribute(root, "paper_rpm");
    out.volumeRatio = h5::readDoubleAttribute(root, "volume_ratio");
    out.particles = static_cast<std::size_t>(h5::readInt64Attribute(root, "particles"));
    // Written since 0.1.0's bed report; older files lack them.
    out.fillFraction = optionalAttribute(root, "bed_fill_fraction");
    out.packingFraction = optionalAttribute(root, "bed_packing_fraction");
    out.steadyFirstFrame =
        static_cast<std::size_t>(h5::readInt64Attribute(root, "steady_first_frame"));
    out.gridOffsets = h5::hasAttribute(root, "grid_offsets")  // 0: written before grid offsets
                          ? static_cast<int>(h5::readInt64Attribute(root, "grid_offsets"))
                          : 0;
  }
};

}  // namespace

std::unique_ptr<AnalysisStep> makeRunStep() {
  return std::make_unique<RunStep>();
}

}  // namespace drumseg::study::analysis_steps
