// The impinging area of Fig. 15 (impinging.h), from the steady-state grid and the active layer's
// temperature of the profile, as attributes of impinging/.
#include "study/analysis/impinging.h"
#include "study/analysis_steps/step.h"

namespace drumseg::study::analysis_steps {
namespace an = drumseg::analysis;
namespace {

class ImpingingStep : public AnalysisStep {
 public:
  void finish(const AnalysisContext& ctx, RunAnalysis& out) override {
    const an::ImpingingArea a =
        an::impingingArea(out.field, out.profile.activeLayerTemperature_m2ps2, ctx.radius_m);
    out.summary.impingingAreaFraction = a.areaFraction;
    out.summary.impingingRelativeDensity = a.relativeDensity;
    out.summary.hottestTemperatureContrast = a.hottestContrast;
    cells_ = a.cells;
  }

  void write(const AnalysisContext&, const RunAnalysis& out, hid_t root) const override {
    h5::Handle g = h5::createGroup(root, "impinging");
    h5::setAttribute(g.id(), "area_fraction", out.summary.impingingAreaFraction);
    h5::setAttribute(g.id(), "relative_density", out.summary.impingingRelativeDensity);
    h5::setAttribute(g.id(), "hottest_contrast", out.summary.hottestTemperatureContrast);
    h5::setAttribute(g.id(), "cells", static_cast<std::int64_t>(cells_));
  }

  void read(hid_t root, RunAnalysis& out) const override {
    an::RunSummary& s = out.summary;
    s.impingingAreaFraction = s.impingingRelativeDensity = s.hottestTemperatureContrast = kNaN;
    if (!h5::exists(root, "impinging")) return;  // analysis.h5 from before the measure: undefined
    h5::Handle g = h5::openGroup(root, "impinging");
    s.impingingAreaFraction = h5::readDoubleAttribute(g.id(), "area_fraction");
    s.impingingRelativeDensity = h5::readDoubleAttribute(g.id(), "relative_density");
    s.hottestTemperatureContrast = h5::readDoubleAttribute(g.id(), "hottest_contrast");
  }

 private:
  int cells_ = 0;
};

}  // namespace

std::unique_ptr<AnalysisStep> makeImpingingStep() { return std::make_unique<ImpingingStep>(); }

}  // namespace drumseg::study::analysis_steps
