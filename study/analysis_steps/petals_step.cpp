// The petals / sun pattern (petals.h) of the steady-state frames, in the drum's frame:
// petals/ and fields/petals.csv.
#include <optional>

#include "study/analysis/petals.h"
#include "study/analysis_steps/step.h"

namespace drumseg::study::analysis_steps {
namespace an = drumseg::analysis;
namespace {

class PetalsStep : public AnalysisStep {
 public:
  void begin(const AnalysisContext& ctx, RunAnalysis&) override { petals_.emplace(ctx.radius_m); }

  void addFrame(const AnalysisContext& ctx, const Frame& f, RunAnalysis&) override {
    if (f.index < ctx.steadyFirstFrame) return;
    petals_->addFrame(f.xy, ctx.diameter_m, ctx.isSmall, ctx.drumAngle_rad[f.index]);
  }

  void finish(const AnalysisContext&, RunAnalysis& out) override {
    out.petals = petals_->result();
    out.summary.petals = out.petals.petals;
  }

  void write(const AnalysisContext&, const RunAnalysis& out, hid_t root) const override {
    h5::Handle g = h5::createGroup(root, "petals");
    h5::setAttribute(g.id(), "petals", static_cast<std::int64_t>(out.petals.petals));
    h5::setAttribute(g.id(), "dominant_mode", static_cast<std::int64_t>(out.petals.dominantMode));
    h5::setAttribute(g.id(), "covered_fraction", out.petals.coveredFraction);
    h5::writeDoubles(g.id(), "angle_rad", out.petals.angle_rad);
    h5::writeDoubles(g.id(), "big_fraction", out.petals.bigFraction);
  }

  void writeTables(const AnalysisContext& ctx, const RunAnalysis& out) const override {
    writeColumnsCsv(
        ctx.outDir / "fields" / "petals.csv",
        {{"angle_rad", out.petals.angle_rad}, {"big_fraction", out.petals.bigFraction}});
  }

  void read(hid_t root, RunAnalysis& out) const override {
    h5::Handle g = h5::openGroup(root, "petals");
    out.petals.petals = static_cast<int>(h5::readInt64Attribute(g.id(), "petals"));
    out.petals.dominantMode = static_cast<int>(h5::readInt64Attribute(g.id(), "dominant_mode"));
    out.petals.coveredFraction = h5::readDoubleAttribute(g.id(), "covered_fraction");
    out.petals.angle_rad = h5::readDoubles(g.id(), "angle_rad");
    out.petals.bigFraction = h5::readDoubles(g.id(), "big_fraction");
  }

 private:
  std::optional<an::PetalAccumulator> petals_;
};

}  // namespace

std::unique_ptr<AnalysisStep> makePetalsStep() {
  return std::make_unique<PetalsStep>();
}

}  // namespace drumseg::study::analysis_steps
