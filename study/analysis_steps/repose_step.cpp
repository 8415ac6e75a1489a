// The repose angle of the free surface per frame (repose.h), and its steady-state mean and
// spread for the summary row. No group of its own: the series goes into lacey/.
#include "study/analysis/series.h"
#include "study/analysis_steps/step.h"

namespace drumseg::study::analysis_steps {
namespace an = drumseg::analysis;
namespace {

class ReposeStep : public AnalysisStep {
 public:
  void addFrame(const AnalysisContext& ctx, const Frame& f, RunAnalysis& out) override {
    const an::ReposeResult r = an::reposeAngle(f.xy, ctx.diameter_m, ctx.radius_m, ctx.repose);
    out.reposeAngle_deg.push_back(r.angle_deg);
  }

  void finish(const AnalysisContext& ctx, RunAnalysis& out) override {
    const an::SeriesStats repose = an::seriesStats(out.reposeAngle_deg, ctx.steadyFirstFrame);
    out.summary.reposeAngle_deg = repose.mean;
    out.summary.reposeSpread_deg = repose.stddev;
  }
};

}  // namespace

std::unique_ptr<AnalysisStep> makeReposeStep() {
  return std::make_unique<ReposeStep>();
}

}  // namespace drumseg::study::analysis_steps
