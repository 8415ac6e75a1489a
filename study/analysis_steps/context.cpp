#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "study/analysis/mixing.h"
#include "study/analysis_steps/step.h"

namespace drumseg::study::analysis_steps {
namespace fs = std::filesystem;
namespace an = drumseg::analysis;

namespace {

// The indices compare small (species 1) with big (species 0) beads: another code, or a bed of
// one kind only, would give M = 0 and a NaN core index with nothing said.
void requireTwoSpecies(const fs::path& runH5, const std::vector<std::uint8_t>& species) {
  std::size_t count[2] = {0, 0};
  for (std::size_t p = 0; p < species.size(); ++p) {
    if (species[p] > 1) {
      throw std::runtime_error(runH5.string() + ": /particles/all/species[" + std::to_string(p) +
                               "] = " + std::to_string(species[p]) +
                               ", allowed 0 (big) or 1 (small)");
    }
    ++count[species[p]];
  }
  if (count[0] == 0 || count[1] == 0) {
    throw std::runtime_error(runH5.string() + ": /particles/all/species holds " +
                             std::to_string(count[0]) + " big (0) and " + std::to_string(count[1]) +
                             " small (1) beads; the mixing indices need both kinds");
  }
}

// The first frame at or after max(last - steadyRevolutions, last / 2) revolutions.
std::size_t steadyFirstFrameOf(const std::vector<double>& revolutions, double steadyRevolutions) {
  const double lastRev = revolutions.back();
  const double steadyFrom = std::max(lastRev - steadyRevolutions, 0.5 * lastRev);
  for (std::size_t i = 0; i < revolutions.size(); ++i)
    if (revolutions[i] >= steadyFrom - 1e-9) return i;
  return revolutions.size() - 1;
}

}  // namespace

AnalysisContext::AnalysisContext(const fs::path& runH5In, const AnalysisSettings& settingsIn,
                                 const fs::path& outDirIn)
    : runH5(runH5In),
      outDir(outDirIn.empty() ? runH5In.parent_path() : outDirIn),
      settings(settingsIn),
      reader(runH5In.string()) {
  const RunMeta& m = meta();
  frames = reader.frameCount();
  particles = m.particleCount();
  if (frames == 0) throw std::runtime_error(runH5.string() + ": no frames to analyse");
  if (!(m.radius_m > 0) || !(m.length_m > 0))
    throw std::runtime_error(runH5.string() + ": parameters radius_m/length_m must be > 0");
  radius_m = m.radius_m;
  length_m = m.length_m;
  requireTwoSpecies(runH5, m.species);
  diameter_m.resize(particles);
  isSmall.resize(particles);
  for (std::size_t p = 0; p < particles; ++p) {
    diameter_m[p] = 2.0 * m.particleRadius_m[p];
    isSmall[p] = m.species[p] == 1 ? 1 : 0;
  }
  smallDiameter_m = an::meanSmallDiameter(diameter_m, isSmall);

  for (std::size_t i = 0; i < frames; ++i) {
    revolutions.push_back(reader.frameRevolutions(i));
    time_s.push_back(reader.frameTime_s(i));
  }
  steadyFirstFrame = steadyFirstFrameOf(revolutions, settings.steadyStateRevolutions);
  try {
    drumAngle_rad = reader.observable("drum_angle");
  } catch (const std::exception&) {
    for (double rev : revolutions) drumAngle_rad.push_back(2.0 * M_PI * rev);
  }

  repose = an::reposeParamsForDrum(radius_m);
  fieldCellSize_m =
      settings.fieldCellSize_m > 0 ? settings.fieldCellSize_m : std::max(radius_m / 20.0, 0.004);
  if (std::isfinite(m.gravity_mps2) && m.gravity_mps2 > 0) gravity_mps2 = m.gravity_mps2;
  omega_radps = m.rpm * 2.0 * M_PI / 60.0;
}

}  // namespace drumseg::study::analysis_steps
