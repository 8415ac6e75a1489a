#include "study/analyze.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "study/analysis/regime.h"
#include "study/analysis/regime_measure.h"
#include "study/analysis/series.h"
#include "study/config.h"
#include "study/h5.h"
#include "study/run_file.h"
#include "study/text_file.h"

namespace drumseg::study {
namespace fs = std::filesystem;
namespace an = drumseg::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double parseNumber(const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("analysis setting '" + key + "' = '" + text + "' is not a number");
}

// Mean of values[first..] skipping NaN.
double tailMean(const std::vector<double>& v, std::size_t first) {
  if (first >= v.size()) return kNaN;
  return an::seriesStats(v, first).mean;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "nan";
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

}  // namespace

AnalysisSettings analysisSettingsFrom(const std::map<std::string, std::string>& settings) {
  AnalysisSettings a;
  for (const auto& [key, value] : settings) {
    if (key == "cell_size_m") {
      a.grid.cellSize_m = parseNumber(key, value);
    } else if (key == "min_occupancy") {
      a.grid.minOccupancy = parseNumber(key, value);
    } else if (key == "surface_rule") {
      if (value != "touching_front" && value != "front_slab")
        throw std::invalid_argument("analysis setting 'surface_rule' = '" + value +
                                    "': allowed touching_front, front_slab");
      a.surfaceRule = value;
    } else if (key == "surface_tolerance_m") {
      a.surfaceTolerance_m = parseNumber(key, value);
    } else if (key == "steady_state_revolutions") {
      a.steadyStateRevolutions = parseNumber(key, value);
    } else if (key == "field_cell_size_m") {
      a.fieldCellSize_m = parseNumber(key, value);
    } else if (key == "profile_band_width_m") {
      a.profileBandWidth_m = parseNumber(key, value);
    } else if (key == "grid_offsets") {
      if (value != "1" && value != "4" && value != "16")
        throw std::invalid_argument("analysis setting 'grid_offsets' = '" + value +
                                    "': allowed values 1, 4, 16");
      a.gridOffsets = std::stoi(value);
    } else {
      throw std::invalid_argument("unknown analysis setting '" + key + "'");
    }
  }
  if (!(a.grid.cellSize_m > 0)) throw std::invalid_argument("analysis.cell_size_m must be > 0");
  if (!(a.steadyStateRevolutions > 0))
    throw std::invalid_argument("analysis.steady_state_revolutions must be > 0");
  return a;
}

namespace {

// The indices compare small (species 1) with big (species 0) beads: another code, or a bed of
// one kind only, would give M = 0 and a NaN core index with nothing said.
void requireTwoSpecies(const fs::path& runH5, const std::vector<std::uint8_t>& species) {
  std::size_t count[2] = {0, 0};
  for (std::size_t p = 0; p < species.size(); ++p) {
    if (species[p] > 1) {
      throw std::runtime_error(runH5.string() + ": /particles/all/species[" + std::to_string(p) + "] = " +
                               std::to_string(species[p]) + ", allowed 0 (big) or 1 (small)");
    }
    ++count[species[p]];
  }
  if (count[0] == 0 || count[1] == 0) {
    throw std::runtime_error(runH5.string() + ": /particles/all/species holds " + std::to_string(count[0]) +
                             " big (0) and " + std::to_string(count[1]) +
                             " small (1) beads; the mixing indices need both kinds");
  }
}

}  // namespace

RunAnalysis analyzeRun(const fs::path& runH5, const AnalysisSettings& settings,
                       const fs::path& outDirIn, std::ostream& log) {
  const auto wallStart = std::chrono::steady_clock::now();
  RunFileReader reader(runH5.string());
  const RunMeta& meta = reader.meta();
  const fs::path outDir = outDirIn.empty() ? runH5.parent_path() : outDirIn;
  const std::size_t frames = reader.frameCount();
  const std::size_t n = meta.particleCount();
  if (frames == 0) throw std::runtime_error(runH5.string() + ": no frames to analyse");
  if (!(meta.radius_m > 0) || !(meta.length_m > 0))
    throw std::runtime_error(runH5.string() + ": parameters radius_m/length_m must be > 0");

  RunAnalysis out;
  out.radius_m = meta.radius_m;
  out.length_m = meta.length_m;
  out.rpm = meta.rpm;
  out.paperRpm = std::isfinite(meta.paperRpm) && meta.paperRpm > 0 ? meta.paperRpm : meta.rpm;
  out.volumeRatio = meta.volumeRatio;
  out.particles = n;
  out.fillFraction = meta.achievedFillFraction;
  out.packingFraction = meta.achievedPackingFraction;
  const double R = meta.radius_m, L = meta.length_m;

  requireTwoSpecies(runH5, meta.species);
  std::vector<double> diameter(n);
  std::vector<std::uint8_t> isSmall(n);
  for (std::size_t p = 0; p < n; ++p) {
    diameter[p] = 2.0 * meta.particleRadius_m[p];
    isSmall[p] = meta.species[p] == 1 ? 1 : 0;
  }
  const bool anySmall = std::find(isSmall.begin(), isSmall.end(), 1) != isSmall.end();
  const double dRef = anySmall ? an::meanSmallDiameter(diameter, isSmall)
                               : an::seriesStats(diameter).mean;

  // Steady-state window: the last steadyStateRevolutions revolutions, at most the second half.
  for (std::size_t i = 0; i < frames; ++i) {
    out.revolutions.push_back(reader.frameRevolutions(i));
    out.time_s.push_back(reader.frameTime_s(i));
  }
  const double lastRev = out.revolutions.back();
  const double steadyFrom = std::max(lastRev - settings.steadyStateRevolutions, 0.5 * lastRev);
  out.steadyFirstFrame = frames - 1;
  for (std::size_t i = 0; i < frames; ++i)
    if (out.revolutions[i] >= steadyFrom - 1e-9) {
      out.steadyFirstFrame = i;
      break;
    }
  std::vector<double> drumAngle;
  try {
    drumAngle = reader.observable("drum_angle");
  } catch (const std::exception&) {
    for (double rev : out.revolutions) drumAngle.push_back(2.0 * M_PI * rev);
  }

  an::RadialParams radialParams;
  // Surface columns scale with the drum (4 mm in the paper's R = 100 mm drum), so that a small
  // drum still has enough columns in the central part of its chord.
  an::ReposeParams reposeParams;
  reposeParams.binWidth_m = std::clamp(R / 25.0, 1e-3, 4e-3);
  an::PetalAccumulator petals(R);
  FrameState state;
  std::vector<Eigen::Vector2d> xy(n), xySurf;
  std::vector<double> dSurf;
  std::vector<std::uint8_t> smallSurf;
  std::vector<double> radialSum;
  std::vector<int> radialCount;
  int radialFrames = 0;
  // The grid offsets (mixing.h); offsets[0] is the paper's grid, so its result is the index the
  // paper's columns report. Per offset, M per frame (for the spread of the steady-state means).
  const std::vector<an::GridOffset> gridOffsets =
      an::gridOffsets(settings.grid.cellSize_m, settings.gridOffsets);
  out.gridOffsets = static_cast<int>(gridOffsets.size());
  std::vector<std::vector<double>> bulkByOffset(gridOffsets.size()),
      surfaceByOffset(gridOffsets.size());

  log << "analyze: " << runH5.string() << ": " << frames << " frames, " << n
      << " particles, steady state from revolution " << fmt(out.revolutions[out.steadyFirstFrame])
      << "\n";
  for (std::size_t i = 0; i < frames; ++i) {
    reader.readFrame(i, state);
    for (std::size_t p = 0; p < n; ++p) xy[p] = state.position[p].head<2>();

    // Front layer: what a camera sees through the front faceplate.
    xySurf.clear();
    dSurf.clear();
    smallSurf.clear();
    for (std::size_t p = 0; p < n; ++p) {
      const double z = state.position[p].z();
      const bool front = settings.surfaceRule == "front_slab"
                             ? z >= 0.5 * L - settings.surfaceTolerance_m
                             : z + 0.5 * diameter[p] >= 0.5 * L - settings.surfaceTolerance_m;
      if (front) {
        xySurf.push_back(xy[p]);
        dSurf.push_back(diameter[p]);
        smallSurf.push_back(isSmall[p]);
      }
    }
    const an::GridMixing bulkGrid =
        an::mixingOverOffsets(xy, diameter, isSmall, R, dRef, settings.grid, gridOffsets);
    const an::GridMixing surfGrid =
        an::mixingOverOffsets(xySurf, dSurf, smallSurf, R, dRef, settings.grid, gridOffsets);
    const an::MixingResult& bulk = bulkGrid.results[0];  // the paper's grid, as mixingIndex()
    const an::MixingResult& surf = surfGrid.results[0];
    out.weightedBulkGridMean.push_back(bulkGrid.mean);
    out.weightedBulkGridSpread.push_back(bulkGrid.spread);
    out.weightedSurfaceGridMean.push_back(surfGrid.mean);
    out.weightedSurfaceGridSpread.push_back(surfGrid.spread);
    for (std::size_t k = 0; k < gridOffsets.size(); ++k) {
      bulkByOffset[k].push_back(bulkGrid.results[k].weightedLacey);
      surfaceByOffset[k].push_back(surfGrid.results[k].weightedLacey);
    }
    out.weightedBulk.push_back(bulk.weightedLacey);
    out.laceyBulk.push_back(bulk.lacey);
    out.weightedSurface.push_back(surf.weightedLacey);
    out.laceySurface.push_back(surf.lacey);
    out.surfaceParticles.push_back(static_cast<int>(xySurf.size()));

    const an::ReposeResult repose = an::reposeAngle(xy, diameter, R, reposeParams);
    out.reposeAngle_deg.push_back(repose.angle_deg);

    const an::RadialSegregation radial =
        an::radialSegregation(xy, diameter, isSmall, R, dRef, radialParams);
    out.coreSegregation.push_back(radial.coreSegregation);
    if (i >= out.steadyFirstFrame) {
      petals.addFrame(xy, diameter, isSmall, drumAngle[i]);
      if (radialSum.empty()) {
        out.radial = radial;
        radialSum.assign(radial.smallFraction.size(), 0.0);
        radialCount.assign(radial.smallFraction.size(), 0);
      }
      for (std::size_t b = 0; b < radial.smallFraction.size(); ++b)
        if (std::isfinite(radial.smallFraction[b])) {
          radialSum[b] += radial.smallFraction[b];
          ++radialCount[b];
        }
      ++radialFrames;
    }
  }
  for (std::size_t b = 0; b < radialSum.size(); ++b)
    out.radial.smallFraction[b] = radialCount[b] > 0 ? radialSum[b] / radialCount[b] : kNaN;
  out.radial.coreSegregation = tailMean(out.coreSegregation, out.steadyFirstFrame);
  out.petals = petals.result();

  // Second pass over the steady state: fields and the profile normal to the mean surface.
  const an::SeriesStats repose = an::seriesStats(out.reposeAngle_deg, out.steadyFirstFrame);
  an::FieldGridParams fieldParams;
  fieldParams.cellSize_m =
      settings.fieldCellSize_m > 0 ? settings.fieldCellSize_m : std::max(R / 20.0, 0.004);
  an::FieldAccumulator field(R, fieldParams);
  an::ProfileParams profileParams;
  profileParams.surfaceAngle_deg = std::isfinite(repose.mean) ? repose.mean : 0.0;
  profileParams.bandWidth_m = std::min(settings.profileBandWidth_m, R);
  profileParams.binWidth_m = std::max(0.002, R / 50.0);
  an::ProfileAccumulator profile(R, profileParams);
  // Flow regime measured from the same frames (regime_measure.h): drum at meta.rpm,
  // counter-clockwise seen from +z (omega > 0), as the engine turns it.
  const double omega_radps = meta.rpm * 2.0 * M_PI / 60.0;
  an::RegimeMeasureParams regimeParams;
  regimeParams.repose = reposeParams;
  if (std::isfinite(meta.gravity_mps2) && meta.gravity_mps2 > 0)
    regimeParams.gravity_mps2 = meta.gravity_mps2;
  if (reader.hasVelocity()) {
    for (std::size_t i = out.steadyFirstFrame; i < frames; ++i) {
      reader.readFrame(i, state);
      field.addFrame(state.position, state.velocity);
      profile.addFrame(state.position, state.velocity);
      out.regimeFrames.push_back(an::measureRegimeFrame(state.position, state.velocity, diameter,
                                                        R, omega_radps, regimeParams));
    }
  }
  out.field = field.result();
  out.profile = profile.result();

  // Summary row.
  an::RunSummary& s = out.summary;
  s.run = meta.label.empty() ? (meta.runId.empty() ? runH5.parent_path().filename().string()
                                                   : meta.runId)
                             : meta.label;
  s.rpm = out.paperRpm;
  s.volumeRatio = meta.volumeRatio;
  const double g = std::isfinite(meta.gravity_mps2) && meta.gravity_mps2 > 0 ? meta.gravity_mps2
                                                                             : 9.81;
  s.froude = an::froudeNumber(R, meta.rpm, g);
  if (reader.hasVelocity()) {
    out.regime = an::classifyRegime(out.regimeFrames, omega_radps);
  } else {
    out.regime.regime = "unknown";  // no velocities: neither flow nor rest can be seen
    out.regime.airborne = out.regime.carried = out.regime.restFraction = kNaN;
    out.regime.flowing = kNaN;
    out.regime.bend_deg = out.regime.bendNoise_deg = kNaN;
  }
  s.regime = out.regime.regime;
  s.airborneFraction = out.regime.airborne;
  s.restFraction = out.regime.restFraction;
  s.surfaceBend_deg = out.regime.bend_deg;
  s.carriedFraction = out.regime.carried;
  s.reposeAngle_deg = repose.mean;
  s.reposeSpread_deg = repose.stddev;
  s.weightedLaceyBulk = tailMean(out.weightedBulk, out.steadyFirstFrame);
  s.weightedLaceySurface = tailMean(out.weightedSurface, out.steadyFirstFrame);
  // Over the grid offsets: the mean is the steady-state mean of the per-frame offset mean; the
  // spread is max - min over the offsets of each offset's own steady-state mean (how far the
  // reported M moves with the grid's placement, not the frame-to-frame scatter).
  s.weightedLaceyBulkGridMean = tailMean(out.weightedBulkGridMean, out.steadyFirstFrame);
  s.weightedLaceySurfaceGridMean = tailMean(out.weightedSurfaceGridMean, out.steadyFirstFrame);
  auto spreadOfMeans = [&](const std::vector<std::vector<double>>& byOffset) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& series : byOffset) {
      const double m = tailMean(series, out.steadyFirstFrame);
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
    return hi >= lo ? hi - lo : kNaN;
  };
  s.weightedLaceyBulkGridSpread = spreadOfMeans(bulkByOffset);
  s.weightedLaceySurfaceGridSpread = spreadOfMeans(surfaceByOffset);
  s.laceyBulk = tailMean(out.laceyBulk, out.steadyFirstFrame);
  s.laceySurface = tailMean(out.laceySurface, out.steadyFirstFrame);
  s.petals = out.petals.petals;
  s.radialSegregation = out.radial.coreSegregation;
  s.activeLayerThickness_m = out.profile.activeLayerThickness_m;
  s.steadyStateTime_s = kNaN;
  s.steadyStateRevolutions = kNaN;
  s.runRevolutions = out.revolutions.back();
  s.runTime_s = out.time_s.back();
  if (frames >= 2) {
    // Of the grid-averaged M, as the verdicts use: the paper grid's alone moves with its placement.
    const an::SteadyState st = an::steadyState(out.revolutions, out.weightedBulkGridMean);
    if (st.reached) {
      s.steadyStateRevolutions = st.time;
      s.steadyStateTime_s = meta.rpm > 0 ? st.time * 60.0 / meta.rpm : kNaN;
    }
  }
  out.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();

  // analysis.h5, written whole to a temporary name and renamed.
  fs::create_directories(outDir / "fields");
  const fs::path h5Path = outDir / "analysis.h5";
  const fs::path h5Tmp = outDir / "analysis.h5.tmp";
  {
    h5::File file = h5::File::create(h5Tmp.string());
    const hid_t root = file.id();
    h5::setAttribute(root, "source", runH5.filename().string());
    h5::setAttribute(root, "cell_size_m", settings.grid.cellSize_m);
    h5::setAttribute(root, "min_occupancy", settings.grid.minOccupancy);
    h5::setAttribute(root, "surface_rule", settings.surfaceRule);
    h5::setAttribute(root, "surface_tolerance_m", settings.surfaceTolerance_m);
    h5::setAttribute(root, "steady_state_revolutions", settings.steadyStateRevolutions);
    h5::setAttribute(root, "repose_bin_width_m", reposeParams.binWidth_m);
    h5::setAttribute(root, "repose_central_fraction", reposeParams.centralFraction);
    h5::setAttribute(root, "field_cell_size_m", fieldParams.cellSize_m);
    h5::setAttribute(root, "equivalent_small_diameter_m", dRef);
    h5::setAttribute(root, "radius_m", R);
    h5::setAttribute(root, "length_m", L);
    h5::setAttribute(root, "rpm", meta.rpm);
    h5::setAttribute(root, "paper_rpm", out.paperRpm);
    h5::setAttribute(root, "volume_ratio", meta.volumeRatio);
    h5::setAttribute(root, "particles", static_cast<std::int64_t>(n));
    h5::setAttribute(root, "bed_fill_fraction", out.fillFraction);
    h5::setAttribute(root, "bed_packing_fraction", out.packingFraction);
    h5::setAttribute(root, "steady_first_frame", static_cast<std::int64_t>(out.steadyFirstFrame));
    h5::setAttribute(root, "grid_offsets", static_cast<std::int64_t>(out.gridOffsets));

    h5::Handle lacey = h5::createGroup(root, "lacey");
    h5::writeDoubles(lacey.id(), "revolutions", out.revolutions);
    h5::writeDoubles(lacey.id(), "time_s", out.time_s);
    h5::writeDoubles(lacey.id(), "weighted_bulk", out.weightedBulk);
    h5::writeDoubles(lacey.id(), "weighted_surface", out.weightedSurface);
    h5::writeDoubles(lacey.id(), "lacey_bulk", out.laceyBulk);
    h5::writeDoubles(lacey.id(), "lacey_surface", out.laceySurface);
    h5::writeDoubles(lacey.id(), "weighted_bulk_grid_mean", out.weightedBulkGridMean);
    h5::writeDoubles(lacey.id(), "weighted_bulk_grid_spread", out.weightedBulkGridSpread);
    h5::writeDoubles(lacey.id(), "weighted_surface_grid_mean", out.weightedSurfaceGridMean);
    h5::writeDoubles(lacey.id(), "weighted_surface_grid_spread", out.weightedSurfaceGridSpread);
    h5::writeDoubles(lacey.id(), "repose_angle_deg", out.reposeAngle_deg);
    h5::writeDoubles(lacey.id(), "core_segregation", out.coreSegregation);
    std::vector<std::int64_t> surfN(out.surfaceParticles.begin(), out.surfaceParticles.end());
    h5::writeInt64s(lacey.id(), "surface_particles", surfN);

    h5::Handle fields = h5::createGroup(root, "fields");
    const auto& f = out.field;
    h5::setAttribute(fields.id(), "nx", static_cast<std::int64_t>(f.nx));
    h5::setAttribute(fields.id(), "ny", static_cast<std::int64_t>(f.ny));
    h5::setAttribute(fields.id(), "cell_size_m", f.cellSize_m);
    h5::setAttribute(fields.id(), "x0_m", f.x0_m);
    h5::setAttribute(fields.id(), "y0_m", f.y0_m);
    h5::setAttribute(fields.id(), "frames", static_cast<std::int64_t>(f.frames));
    const hsize_t ny = static_cast<hsize_t>(f.ny), nx = static_cast<hsize_t>(f.nx);
    h5::writeDoubles2D(fields.id(), "vx_mps", f.vx_mps.data(), ny, nx);
    h5::writeDoubles2D(fields.id(), "vy_mps", f.vy_mps.data(), ny, nx);
    h5::writeDoubles2D(fields.id(), "temperature_m2ps2", f.temperature_m2ps2.data(), ny, nx);
    h5::writeDoubles2D(fields.id(), "temperature_cell_mean_m2ps2",
                       f.temperatureCellMean_m2ps2.data(), ny, nx);
    std::vector<double> samples(f.samples.begin(), f.samples.end());
    h5::writeDoubles2D(fields.id(), "samples", samples.data(), ny, nx);

    h5::Handle prof = h5::createGroup(root, "profile");
    const auto& p = out.profile;
    h5::setAttribute(prof.id(), "surface_angle_deg", profileParams.surfaceAngle_deg);
    h5::setAttribute(prof.id(), "band_width_m", profileParams.bandWidth_m);
    h5::setAttribute(prof.id(), "surface_m", p.surface_m);
    h5::setAttribute(prof.id(), "active_layer_base_m", p.activeLayerBase_m);
    h5::setAttribute(prof.id(), "active_layer_thickness_m", p.activeLayerThickness_m);
    h5::setAttribute(prof.id(), "active_layer_temperature_m2ps2", p.activeLayerTemperature_m2ps2);
    h5::setAttribute(prof.id(), "frames", static_cast<std::int64_t>(p.frames));
    h5::writeDoubles(prof.id(), "s_m", p.s_m);
    h5::writeDoubles(prof.id(), "along_surface_mps", p.alongSurface_mps);
    h5::writeDoubles(prof.id(), "normal_mps", p.normal_mps);
    h5::writeDoubles(prof.id(), "temperature_m2ps2", p.temperature_m2ps2);
    h5::writeDoubles(prof.id(), "samples_per_frame", p.samplesPerFrame);

    h5::Handle rad = h5::createGroup(root, "radial");
    h5::writeDoubles(rad.id(), "r_inner_m", out.radial.rInner_m);
    h5::writeDoubles(rad.id(), "r_outer_m", out.radial.rOuter_m);
    h5::writeDoubles(rad.id(), "small_fraction", out.radial.smallFraction);
    h5::setAttribute(rad.id(), "core_segregation", out.radial.coreSegregation);
    h5::setAttribute(rad.id(), "overall_small_fraction", out.radial.overallSmallFraction);

    h5::Handle pet = h5::createGroup(root, "petals");
    h5::setAttribute(pet.id(), "petals", static_cast<std::int64_t>(out.petals.petals));
    h5::setAttribute(pet.id(), "dominant_mode", static_cast<std::int64_t>(out.petals.dominantMode));
    h5::setAttribute(pet.id(), "covered_fraction", out.petals.coveredFraction);
    h5::writeDoubles(pet.id(), "angle_rad", out.petals.angle_rad);
    h5::writeDoubles(pet.id(), "big_fraction", out.petals.bigFraction);

    h5::Handle reg = h5::createGroup(root, "regime");
    {
      std::vector<double> airborne, flowing, bend, carried, lower, middle, upper;
      for (const an::RegimeFrame& f : out.regimeFrames) {
        airborne.push_back(f.airborne);
        flowing.push_back(f.flowing);
        bend.push_back(f.bend_deg);
        carried.push_back(f.carried);
        lower.push_back(f.thirdAngle_deg[0]);
        middle.push_back(f.thirdAngle_deg[1]);
        upper.push_back(f.thirdAngle_deg[2]);
      }
      h5::setAttribute(reg.id(), "first_frame", static_cast<std::int64_t>(out.steadyFirstFrame));
      h5::setAttribute(reg.id(), "regime", out.regime.regime);
      h5::setAttribute(reg.id(), "bend_noise_deg", out.regime.bendNoise_deg);
      h5::setAttribute(reg.id(), "flowing_fraction", out.regime.flowing);
      h5::writeDoubles(reg.id(), "airborne", airborne);
      h5::writeDoubles(reg.id(), "flowing", flowing);
      h5::writeDoubles(reg.id(), "bend_deg", bend);
      h5::writeDoubles(reg.id(), "carried", carried);
      h5::writeDoubles(reg.id(), "lower_third_angle_deg", lower);
      h5::writeDoubles(reg.id(), "middle_third_angle_deg", middle);
      h5::writeDoubles(reg.id(), "upper_third_angle_deg", upper);
    }

    h5::Handle sum = h5::createGroup(root, "summary");
    h5::setAttribute(sum.id(), "run", s.run);
    h5::setAttribute(sum.id(), "regime", s.regime);
    h5::setAttribute(sum.id(), "froude", s.froude);
    h5::setAttribute(sum.id(), "airborne_fraction", s.airborneFraction);
    h5::setAttribute(sum.id(), "rest_fraction", s.restFraction);
    h5::setAttribute(sum.id(), "surface_bend_deg", s.surfaceBend_deg);
    h5::setAttribute(sum.id(), "carried_fraction", s.carriedFraction);
    h5::setAttribute(sum.id(), "repose_angle_deg", s.reposeAngle_deg);
    h5::setAttribute(sum.id(), "repose_spread_deg", s.reposeSpread_deg);
    h5::setAttribute(sum.id(), "weighted_lacey_bulk", s.weightedLaceyBulk);
    h5::setAttribute(sum.id(), "weighted_lacey_surface", s.weightedLaceySurface);
    h5::setAttribute(sum.id(), "weighted_lacey_bulk_grid_mean", s.weightedLaceyBulkGridMean);
    h5::setAttribute(sum.id(), "weighted_lacey_bulk_grid_spread", s.weightedLaceyBulkGridSpread);
    h5::setAttribute(sum.id(), "weighted_lacey_surface_grid_mean", s.weightedLaceySurfaceGridMean);
    h5::setAttribute(sum.id(), "weighted_lacey_surface_grid_spread",
                     s.weightedLaceySurfaceGridSpread);
    h5::setAttribute(sum.id(), "lacey_bulk", s.laceyBulk);
    h5::setAttribute(sum.id(), "lacey_surface", s.laceySurface);
    h5::setAttribute(sum.id(), "active_layer_thickness_m", s.activeLayerThickness_m);
    h5::setAttribute(sum.id(), "steady_state_time_s", s.steadyStateTime_s);
    h5::setAttribute(sum.id(), "steady_state_revolutions", s.steadyStateRevolutions);
    h5::setAttribute(sum.id(), "run_revolutions", s.runRevolutions);
    h5::setAttribute(sum.id(), "run_time_s", s.runTime_s);
    h5::setAttribute(sum.id(), "analysis_seconds", out.seconds);
  }
  fs::rename(h5Tmp, h5Path);

  // CSV tables.
  {
    std::ostringstream c;
    c << "revolutions,time_s,weighted_lacey_bulk,weighted_lacey_surface,lacey_bulk,"
         "lacey_surface,surface_particles,repose_angle_deg,core_segregation,"
         "weighted_bulk_grid_mean,weighted_bulk_grid_spread,weighted_surface_grid_mean,"
         "weighted_surface_grid_spread\n";
    for (std::size_t i = 0; i < frames; ++i)
      c << fmt(out.revolutions[i]) << ',' << fmt(out.time_s[i]) << ','
        << fmt(out.weightedBulk[i]) << ',' << fmt(out.weightedSurface[i]) << ','
        << fmt(out.laceyBulk[i]) << ',' << fmt(out.laceySurface[i]) << ','
        << out.surfaceParticles[i] << ',' << fmt(out.reposeAngle_deg[i]) << ','
        << fmt(out.coreSegregation[i]) << ',' << fmt(out.weightedBulkGridMean[i]) << ','
        << fmt(out.weightedBulkGridSpread[i]) << ',' << fmt(out.weightedSurfaceGridMean[i])
        << ',' << fmt(out.weightedSurfaceGridSpread[i]) << '\n';
    writeTextAtomic(outDir / "lacey.csv", c.str());
  }
  {
    std::ostringstream c;
    c << "i,j,x_m,y_m,vx_mps,vy_mps,temperature_m2ps2,temperature_cell_mean_m2ps2,samples\n";
    const auto& f = out.field;
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const std::size_t k = f.index(i, j);
        if (f.samples[k] == 0) continue;
        const Eigen::Vector2d c0 = f.cellCentre(i, j);
        c << i << ',' << j << ',' << fmt(c0.x()) << ',' << fmt(c0.y()) << ','
          << fmt(f.vx_mps[k]) << ',' << fmt(f.vy_mps[k]) << ',' << fmt(f.temperature_m2ps2[k])
          << ',' << fmt(f.temperatureCellMean_m2ps2[k]) << ',' << f.samples[k] << '\n';
      }
    writeTextAtomic(outDir / "fields" / "velocity_temperature.csv", c.str());
  }
  {
    std::ostringstream c;
    c << "s_m,along_surface_mps,normal_mps,temperature_m2ps2,samples_per_frame\n";
    const auto& p = out.profile;
    for (std::size_t b = 0; b < p.s_m.size(); ++b)
      c << fmt(p.s_m[b]) << ',' << fmt(p.alongSurface_mps[b]) << ',' << fmt(p.normal_mps[b])
        << ',' << fmt(p.temperature_m2ps2[b]) << ',' << fmt(p.samplesPerFrame[b]) << '\n';
    writeTextAtomic(outDir / "fields" / "profile.csv", c.str());
  }
  {
    std::ostringstream c;
    c << "r_inner_m,r_outer_m,small_fraction\n";
    for (std::size_t b = 0; b < out.radial.smallFraction.size(); ++b)
      c << fmt(out.radial.rInner_m[b]) << ',' << fmt(out.radial.rOuter_m[b]) << ','
        << fmt(out.radial.smallFraction[b]) << '\n';
    writeTextAtomic(outDir / "fields" / "radial.csv", c.str());
  }
  {
    std::ostringstream c;
    c << "angle_rad,big_fraction\n";
    for (std::size_t b = 0; b < out.petals.angle_rad.size(); ++b)
      c << fmt(out.petals.angle_rad[b]) << ',' << fmt(out.petals.bigFraction[b]) << '\n';
    writeTextAtomic(outDir / "fields" / "petals.csv", c.str());
  }
  log << "analyze: M over " << out.gridOffsets << " grid offsets: bulk "
      << fmt(s.weightedLaceyBulkGridMean) << " (spread " << fmt(s.weightedLaceyBulkGridSpread)
      << "), surface " << fmt(s.weightedLaceySurfaceGridMean) << " (spread "
      << fmt(s.weightedLaceySurfaceGridSpread) << ")\n";
  log << "analyze: M bulk " << fmt(s.weightedLaceyBulk) << ", surface "
      << fmt(s.weightedLaceySurface) << ", repose " << fmt(s.reposeAngle_deg) << " deg, core "
      << fmt(s.radialSegregation) << ", petals " << s.petals << ", " << s.regime << " (airborne "
      << fmt(s.airborneFraction) << ", rest " << fmt(s.restFraction) << ", bend "
      << fmt(s.surfaceBend_deg) << " deg, carried " << fmt(s.carriedFraction) << "; Fr "
      << fmt(s.froude) << "), " << std::fixed << std::setprecision(2) << out.seconds << " s\n";
  return out;
}

namespace {

// An attribute that files written before it lack: `fallback` there.
double optionalAttribute(hid_t object, const char* name, double fallback = kNaN) {
  return h5::hasAttribute(object, name) ? h5::readDoubleAttribute(object, name) : fallback;
}

}  // namespace

RunAnalysis readRunAnalysis(const fs::path& analysisH5) {
  RunAnalysis out;
  h5::File file = h5::File::openReadOnly(analysisH5.string());
  const hid_t root = file.id();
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
  {
    h5::Handle g = h5::openGroup(root, "lacey");
    out.revolutions = h5::readDoubles(g.id(), "revolutions");
    out.time_s = h5::readDoubles(g.id(), "time_s");
    out.weightedBulk = h5::readDoubles(g.id(), "weighted_bulk");
    out.weightedSurface = h5::readDoubles(g.id(), "weighted_surface");
    out.laceyBulk = h5::readDoubles(g.id(), "lacey_bulk");
    out.laceySurface = h5::readDoubles(g.id(), "lacey_surface");
    if (h5::exists(g.id(), "weighted_bulk_grid_mean")) {  // written since the grid offsets
      out.weightedBulkGridMean = h5::readDoubles(g.id(), "weighted_bulk_grid_mean");
      out.weightedBulkGridSpread = h5::readDoubles(g.id(), "weighted_bulk_grid_spread");
      out.weightedSurfaceGridMean = h5::readDoubles(g.id(), "weighted_surface_grid_mean");
      out.weightedSurfaceGridSpread = h5::readDoubles(g.id(), "weighted_surface_grid_spread");
    }
    out.reposeAngle_deg = h5::readDoubles(g.id(), "repose_angle_deg");
    out.coreSegregation = h5::readDoubles(g.id(), "core_segregation");
    for (auto v : h5::readInt64s(g.id(), "surface_particles"))
      out.surfaceParticles.push_back(static_cast<int>(v));
  }
  {
    h5::Handle g = h5::openGroup(root, "fields");
    auto& f = out.field;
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
  {
    h5::Handle g = h5::openGroup(root, "profile");
    auto& p = out.profile;
    p.surface_m = h5::readDoubleAttribute(g.id(), "surface_m");
    p.activeLayerBase_m = h5::readDoubleAttribute(g.id(), "active_layer_base_m");
    p.activeLayerThickness_m = h5::readDoubleAttribute(g.id(), "active_layer_thickness_m");
    p.activeLayerTemperature_m2ps2 =
        h5::readDoubleAttribute(g.id(), "active_layer_temperature_m2ps2");
    p.frames = static_cast<int>(h5::readInt64Attribute(g.id(), "frames"));
    p.s_m = h5::readDoubles(g.id(), "s_m");
    p.alongSurface_mps = h5::readDoubles(g.id(), "along_surface_mps");
    p.normal_mps = h5::readDoubles(g.id(), "normal_mps");
    p.temperature_m2ps2 = h5::readDoubles(g.id(), "temperature_m2ps2");
    p.samplesPerFrame = h5::readDoubles(g.id(), "samples_per_frame");
  }
  {
    h5::Handle g = h5::openGroup(root, "radial");
    out.radial.rInner_m = h5::readDoubles(g.id(), "r_inner_m");
    out.radial.rOuter_m = h5::readDoubles(g.id(), "r_outer_m");
    out.radial.smallFraction = h5::readDoubles(g.id(), "small_fraction");
    out.radial.coreSegregation = h5::readDoubleAttribute(g.id(), "core_segregation");
    out.radial.overallSmallFraction = h5::readDoubleAttribute(g.id(), "overall_small_fraction");
  }
  {
    h5::Handle g = h5::openGroup(root, "petals");
    out.petals.petals = static_cast<int>(h5::readInt64Attribute(g.id(), "petals"));
    out.petals.dominantMode = static_cast<int>(h5::readInt64Attribute(g.id(), "dominant_mode"));
    out.petals.coveredFraction = h5::readDoubleAttribute(g.id(), "covered_fraction");
    out.petals.angle_rad = h5::readDoubles(g.id(), "angle_rad");
    out.petals.bigFraction = h5::readDoubles(g.id(), "big_fraction");
  }
  if (h5::exists(root, "regime")) {  // written since the regime is measured
    h5::Handle g = h5::openGroup(root, "regime");
    const std::vector<double> airborne = h5::readDoubles(g.id(), "airborne"),
                              flowing = h5::readDoubles(g.id(), "flowing"),
                              bend = h5::readDoubles(g.id(), "bend_deg"),
                              carried = h5::readDoubles(g.id(), "carried"),
                              lower = h5::readDoubles(g.id(), "lower_third_angle_deg"),
                              middle = h5::readDoubles(g.id(), "middle_third_angle_deg"),
                              upper = h5::readDoubles(g.id(), "upper_third_angle_deg");
    for (std::size_t i = 0; i < airborne.size(); ++i) {
      an::RegimeFrame f;
      f.airborne = airborne[i];
      f.flowing = i < flowing.size() ? flowing[i] : kNaN;
      f.bend_deg = i < bend.size() ? bend[i] : kNaN;
      f.carried = i < carried.size() ? carried[i] : kNaN;
      f.thirdAngle_deg = {i < lower.size() ? lower[i] : kNaN, i < middle.size() ? middle[i] : kNaN,
                          i < upper.size() ? upper[i] : kNaN};
      f.thirdAngleSE_deg = {kNaN, kNaN, kNaN};  // not stored
      out.regimeFrames.push_back(f);
    }
    out.regime.regime = h5::readStringAttribute(g.id(), "regime");
    out.regime.bendNoise_deg = h5::readDoubleAttribute(g.id(), "bend_noise_deg");
    out.regime.flowing = h5::readDoubleAttribute(g.id(), "flowing_fraction");
  }
  {
    h5::Handle g = h5::openGroup(root, "summary");
    auto& s = out.summary;
    s.run = h5::readStringAttribute(g.id(), "run");
    s.regime = h5::readStringAttribute(g.id(), "regime");
    s.rpm = out.paperRpm;
    s.volumeRatio = out.volumeRatio;
    s.froude = h5::readDoubleAttribute(g.id(), "froude");
    // The measured regime's numbers, written since the regime is measured; older files lack them.
    s.airborneFraction = optionalAttribute(g.id(), "airborne_fraction");
    s.restFraction = optionalAttribute(g.id(), "rest_fraction");
    s.surfaceBend_deg = optionalAttribute(g.id(), "surface_bend_deg");
    s.carriedFraction = optionalAttribute(g.id(), "carried_fraction");
    out.regime.airborne = s.airborneFraction;
    out.regime.restFraction = s.restFraction;
    out.regime.bend_deg = s.surfaceBend_deg;
    out.regime.carried = s.carriedFraction;
    if (out.regime.regime.empty()) out.regime.regime = s.regime;
    out.regime.frames = static_cast<int>(out.regimeFrames.size());
    s.reposeAngle_deg = h5::readDoubleAttribute(g.id(), "repose_angle_deg");
    s.reposeSpread_deg = h5::readDoubleAttribute(g.id(), "repose_spread_deg");
    s.weightedLaceyBulk = h5::readDoubleAttribute(g.id(), "weighted_lacey_bulk");
    s.weightedLaceySurface = h5::readDoubleAttribute(g.id(), "weighted_lacey_surface");
    // Over the grid offsets; NaN in files written before them.
    s.weightedLaceyBulkGridMean = optionalAttribute(g.id(), "weighted_lacey_bulk_grid_mean");
    s.weightedLaceyBulkGridSpread = optionalAttribute(g.id(), "weighted_lacey_bulk_grid_spread");
    s.weightedLaceySurfaceGridMean = optionalAttribute(g.id(), "weighted_lacey_surface_grid_mean");
    s.weightedLaceySurfaceGridSpread = optionalAttribute(g.id(), "weighted_lacey_surface_grid_spread");
    s.laceyBulk = h5::readDoubleAttribute(g.id(), "lacey_bulk");
    s.laceySurface = h5::readDoubleAttribute(g.id(), "lacey_surface");
    s.petals = out.petals.petals;
    s.radialSegregation = out.radial.coreSegregation;
    s.activeLayerThickness_m = h5::readDoubleAttribute(g.id(), "active_layer_thickness_m");
    s.steadyStateTime_s = h5::readDoubleAttribute(g.id(), "steady_state_time_s");
    s.steadyStateRevolutions = h5::readDoubleAttribute(g.id(), "steady_state_revolutions");
    // The run's length; older files lack it: their last frame says the same.
    s.runRevolutions = optionalAttribute(g.id(), "run_revolutions", out.revolutions.empty() ? kNaN : out.revolutions.back());
    s.runTime_s = optionalAttribute(g.id(), "run_time_s", out.time_s.empty() ? kNaN : out.time_s.back());
    out.seconds = h5::readDoubleAttribute(g.id(), "analysis_seconds");
  }
  return out;
}

int analyzeCommand(const std::vector<std::string>& argsIn) {
  std::vector<std::string> args = argsIn;
  fs::path outDir;
  std::map<std::string, std::string> overrides;
  std::vector<std::string> inputs;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument("option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--out") outDir = value();
    else if (a == "--cell-size-m") overrides["cell_size_m"] = value();
    else if (a == "--min-occupancy") overrides["min_occupancy"] = value();
    else if (a == "--steady-revolutions") overrides["steady_state_revolutions"] = value();
    else if (a == "--surface-tolerance-m") overrides["surface_tolerance_m"] = value();
    else if (a == "--grid-offsets") overrides["grid_offsets"] = value();
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option " + a);
    else inputs.push_back(a);
  }
  if (inputs.size() != 1) {
    std::cerr << "usage: drumseg analyze RUN.h5 [--out DIR] [--cell-size-m X] "
                 "[--min-occupancy N] [--steady-revolutions N] [--surface-tolerance-m X] "
                 "[--grid-offsets 1|4|16]\n";
    return 2;
  }
  const fs::path run = inputs[0];
  if (!fs::exists(run)) throw std::runtime_error(run.string() + ": no such file");
  // The study's settings when the run came from `drumseg plan`, else the defaults.
  std::map<std::string, std::string> settings;
  if (fs::exists(run.parent_path() / "analysis.yaml"))
    settings = loadAnalysisSettings(run.string());
  for (const auto& [k, v] : overrides) settings[k] = v;
  analyzeRun(run, analysisSettingsFrom(settings), outDir, std::cout);
  return 0;
}

}  // namespace drumseg::study
