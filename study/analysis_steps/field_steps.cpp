// The steady-state velocity and granular temperature (fields.h): on a grid over the
// cross-section (fields/, fields/velocity_temperature.csv) and along the line through the centre
// normal to the mean surface (profile/, fields/profile.csv). From the second pass: a run
// without velocities gets empty fields.
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "study/analysis/fields.h"
#include "study/analysis/series.h"
#include "study/analysis_steps/step.h"
#include "study/storage/text_file.h"

namespace drumseg::study::analysis_steps {
namespace an = drumseg::analysis;
namespace {

class FieldStep : public AnalysisStep {
 public:
  void begin(const AnalysisContext& ctx, RunAnalysis&) override {
    an::FieldGridParams params;
    params.cellSize_m = ctx.fieldCellSize_m;
    field_.emplace(ctx.radius_m, params);
  }

  void addSteadyFrame(const AnalysisContext&, const FrameState& state, RunAnalysis&) override {
    field_->addFrame(state.position, state.velocity);
  }

  void finish(const AnalysisContext&, RunAnalysis& out) override { out.field = field_->result(); }

  void write(const AnalysisContext&, const RunAnalysis& out, hid_t root) const override {
    h5::Handle g = h5::createGroup(root, "fields");
    const an::VelocityField& f = out.field;
    h5::setAttribute(g.id(), "nx", static_cast<std::int64_t>(f.nx));
    h5::setAttribute(g.id(), "ny", static_cast<std::int64_t>(f.ny));
    h5::setAttribute(g.id(), "cell_size_m", f.cellSize_m);
    h5::setAttribute(g.id(), "x0_m", f.x0_m);
    h5::setAttribute(g.id(), "y0_m", f.y0_m);
    h5::setAttribute(g.id(), "frames", static_cast<std::int64_t>(f.frames));
    const hsize_t ny = static_cast<hsize_t>(f.ny), nx = static_cast<hsize_t>(f.nx);
    h5::writeDoubles2D(g.id(), "vx_mps", f.vx_mps.data(), ny, nx);
    h5::writeDoubles2D(g.id(), "vy_mps", f.vy_mps.data(), ny, nx);
    h5::writeDoubles2D(g.id(), "temperature_m2ps2", f.temperature_m2ps2.data(), ny, nx);
    h5::writeDoubles2D(g.id(), "temperature_cell_mean_m2ps2", f.temperatureCellMean_m2ps2.data(),
                       ny, nx);
    std::vector<double> samples(f.samples.begin(), f.samples.end());
    h5::writeDoubles2D(g.id(), "samples", samples.data(), ny, nx);
  }

  void writeTables(const AnalysisContext& ctx, const RunAnalysis& out) const override {
    std::ostringstream c;
    c << "i,j,x_m,y_m,vx_mps,vy_mps,temperature_m2ps2,temperature_cell_mean_m2ps2,samples\n";
    const an::VelocityField& f = out.field;
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const std::size_t k = f.index(i, j);
        if (f.samples[k] == 0) continue;
        const Eigen::Vector2d c0 = f.cellCentre(i, j);
        c << i << ',' << j << ',' << fmt(c0.x()) << ',' << fmt(c0.y()) << ',' << fmt(f.vx_mps[k])
          << ',' << fmt(f.vy_mps[k]) << ',' << fmt(f.temperature_m2ps2[k]) << ','
          << fmt(f.temperatureCellMean_m2ps2[k]) << ',' << f.samples[k] << '\n';
      }
    writeTextAtomic(ctx.outDir / "fields" / "velocity_temperature.csv", c.str());
  }

  void read(hid_t root, RunAnalysis& out) const override {
    h5::Handle g = h5::openGroup(root, "fields");
    an::VelocityField& f = out.field;
    f.nx = static_cast<int>(h5::readInt64Attribute(g.id(), "nx"));
    f.ny = static_cast<int>(h5::readInt64Attribute(g.id(), "ny"));
    f.cellSize_m = h5::readDoubleAttribute(g.id(), "cell_size_m");
    f.x0_m = h5::readDoubleAttribute(g.id(), "x0_m");
    f.y0_m = h5::readDoubleAttribute(g.id(), "y0_m");
    f.frames = static_cast<int>(h5::readInt64Attribute(g.id(), "frames"));
    f.vx_mps = h5::readDoubles(g.id(), "vx_mps");
    f.vy_mps = h5::readDoubles(g.id(), "vy_mps");
    f.temperature_m2ps2 = h5::readDoubles(g.id(), "temperature_m2ps2");
    f.temperatureCellMean_m2ps2 = h5::readDoubles(g.id(), "temperature_cell_mean_m2ps2");
    for (double v : h5::readDoubles(g.id(), "samples"))
      f.samples.push_back(static_cast<std::int64_t>(v));
  }

 private:
  std::optional<an::FieldAccumulator> field_;
};

class ProfileStep : public AnalysisStep {
 public:
  // The profile's line is normal to the steady-state mean surface of the first pass.
  void endFrames(const AnalysisContext& ctx, RunAnalysis& out) override {
    const double R = ctx.radius_m;
    const double reposeMean_deg = an::seriesStats(out.reposeAngle_deg, ctx.steadyFirstFrame).mean;
    params_.surfaceAngle_deg = std::isfinite(reposeMean_deg) ? reposeMean_deg : 0.0;
    params_.bandWidth_m = std::min(ctx.settings.profileBandWidth_m, R);
    params_.binWidth_m = std::max(0.002, R / 50.0);
    profile_.emplace(R, params_);
  }

  void addSteadyFrame(const AnalysisContext&, const FrameState& state, RunAnalysis&) override {
    profile_->addFrame(state.position, state.velocity);
  }

  void finish(const AnalysisContext&, RunAnalysis& out) override {
    out.profile = profile_->result();
    out.summary.activeLayerThickness_m = out.profile.activeLayerThickness_m;
    out.summary.activeLayerTemperature_m2ps2 = out.profile.activeLayerTemperature_m2ps2;
    out.summary.activeLayerShearRate_1ps = out.profile.activeLayerShearRate_1ps;
  }

  void write(const AnalysisContext&, const RunAnalysis& out, hid_t root) const override {
    h5::Handle g = h5::createGroup(root, "profile");
    const an::VelocityProfile& p = out.profile;
    h5::setAttribute(g.id(), "surface_angle_deg", params_.surfaceAngle_deg);
    h5::setAttribute(g.id(), "band_width_m", params_.bandWidth_m);
    h5::setAttribute(g.id(), "surface_m", p.surface_m);
    h5::setAttribute(g.id(), "active_layer_base_m", p.activeLayerBase_m);
    h5::setAttribute(g.id(), "active_layer_thickness_m", p.activeLayerThickness_m);
    h5::setAttribute(g.id(), "active_layer_temperature_m2ps2", p.activeLayerTemperature_m2ps2);
    h5::setAttribute(g.id(), "active_layer_shear_rate_1ps", p.activeLayerShearRate_1ps);
    h5::setAttribute(g.id(), "frames", static_cast<std::int64_t>(p.frames));
    h5::writeDoubles(g.id(), "s_m", p.s_m);
    h5::writeDoubles(g.id(), "along_surface_mps", p.alongSurface_mps);
    h5::writeDoubles(g.id(), "normal_mps", p.normal_mps);
    h5::writeDoubles(g.id(), "temperature_m2ps2", p.temperature_m2ps2);
    h5::writeDoubles(g.id(), "samples_per_frame", p.samplesPerFrame);
  }

  void writeTables(const AnalysisContext& ctx, const RunAnalysis& out) const override {
    const an::VelocityProfile& p = out.profile;
    writeColumnsCsv(ctx.outDir / "fields" / "profile.csv",
                    {{"s_m", p.s_m},
                     {"along_surface_mps", p.alongSurface_mps},
                     {"normal_mps", p.normal_mps},
                     {"temperature_m2ps2", p.temperature_m2ps2},
                     {"samples_per_frame", p.samplesPerFrame}});
  }

  void read(hid_t root, RunAnalysis& out) const override {
    h5::Handle g = h5::openGroup(root, "profile");
    an::VelocityProfile& p = out.profile;
    p.surface_m = h5::readDoubleAttribute(g.id(), "surface_m");
    p.activeLayerBase_m = h5::readDoubleAttribute(g.id(), "active_layer_base_m");
    p.activeLayerThickness_m = h5::readDoubleAttribute(g.id(), "active_layer_thickness_m");
    p.activeLayerTemperature_m2ps2 =
        h5::readDoubleAttribute(g.id(), "active_layer_temperature_m2ps2");
    p.activeLayerShearRate_1ps = optionalAttribute(g.id(), "active_layer_shear_rate_1ps");  // NaN: older file
    out.summary.activeLayerThickness_m = p.activeLayerThickness_m;
    out.summary.activeLayerTemperature_m2ps2 = p.activeLayerTemperature_m2ps2;
    out.summary.activeLayerShearRate_1ps = p.activeLayerShearRate_1ps;
    p.frames = static_cast<int>(h5::readInt64Attribute(g.id(), "frames"));
    p.s_m = h5::readDoubles(g.id(), "s_m");
    p.alongSurface_mps = h5::readDoubles(g.id(), "along_surface_mps");
    p.normal_mps = h5::readDoubles(g.id(), "normal_mps");
    p.temperature_m2ps2 = h5::readDoubles(g.id(), "temperature_m2ps2");
    p.samplesPerFrame = h5::readDoubles(g.id(), "samples_per_frame");
  }

 private:
  an::ProfileParams params_;
  std::optional<an::ProfileAccumulator> profile_;
};

}  // namespace

std::unique_ptr<AnalysisStep> makeFieldStep() {
  return std::make_unique<FieldStep>();
}
std::unique_ptr<AnalysisStep> makeProfileStep() {
  return std::make_unique<ProfileStep>();
}

}  // namespace drumseg::study::analysis_steps
