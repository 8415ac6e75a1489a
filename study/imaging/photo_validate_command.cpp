// `drumseg photo-validate INPUT... [--frame K] [--out DIR] [--clean PNG]... [scene options]`:
// the bright-spot method on POV-Ray photos of frames (run.h5 files or settled beds), scored
// against what the camera sees, the frames pooled as one sample (the paper pooled 19
// sub-images), the paper's accuracy table beside ours, and robustness curves
// (photo_validate.h). Writes DIR/:
//   report.md              the table beside the paper's numbers, per tile, where the method breaks
//   robustness.csv / .png  recognition and index error against each camera effect
//   <stem>_render.png      POV-Ray's picture of each input; <stem>_crop.png a 3x crop of its bed
//   <stem>_annotated.png   detections, missed beads (yellow) and the sub-images (white)
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "render/chart.h"
#include "render/context.h"
#include "study/analysis/csv.h"
#include "study/imaging/cli_args.h"
#include "study/imaging/photo_validate.h"
#include "study/imaging/povray_command.h"
#include "study/storage/run_file.h"

namespace drumseg::imaging {

namespace {

namespace fs = std::filesystem;

// One input of the sample: its frame, POV-Ray photo (or the --clean picture given) and score.
struct Tile {
  std::string input, clean, stem;
  long frameIndex = -1;
  bool turned = false;  // a bed at rest, given solid-body velocities for the motion blur
  BedFrame frame;
  PovrayPhoto photo;
  ScoredPhoto scored;
};

std::string pct(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", 100 * f);
  return b;
}
std::string f4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

// "meets" when ours is at least as good as the paper's number (rates: >=, errors: <=).
std::string verdict(double ours, double paper, bool higherIsBetter) {
  const bool ok = higherIsBetter ? ours >= paper : ours <= paper;
  return ok ? "meets" : "misses";
}

std::string tableText(const PooledScore& p) {
  const auto& w = p.whole;
  const auto& u = p.subImages;
  std::ostringstream o;
  o << "| quantity | paper (19 sub-images, real photos) | ours (" << p.subImagesUsed
    << " sub-images of 150x150 px) | verdict | ours (whole pictures) |\n|---|---|---|---|---|\n";
  auto row = [&](const std::string& q, const std::string& paper, const std::string& sub,
                 const std::string& v, const std::string& whole) {
    o << "| " << q << " | " << paper << " | " << sub << " | " << v << " | " << whole << " |\n";
  };
  auto pair = [](int a, int b) { return std::to_string(a) + " / " + std::to_string(b); };
  row("true big / small beads", "1540 / 5234", pair(u.trueBig, u.trueSmall),
      u.trueBig >= 1500 && u.trueSmall >= 5000 ? "as many" : "fewer", pair(w.trueBig, w.trueSmall));
  row("detected big / small", "1547 / 5271", pair(u.detectedBig, u.detectedSmall), "",
      pair(w.detectedBig, w.detectedSmall));
  row("count rate big (1 - \\|N_det - N_true\\| / N_true)", "99.55%", pct(u.bigCountRate()),
      verdict(u.bigCountRate(), 0.9955, true), pct(w.bigCountRate()));
  row("count rate small", "99.29%", pct(u.smallCountRate()), verdict(u.smallCountRate(), 0.9929, true),
      pct(w.smallCountRate()));
  row("recognition big (matched, right class)", "- (not measured)", pct(u.bigRecognition()), "",
      pct(w.bigRecognition()));
  row("recognition small", "- (not measured)", pct(u.smallRecognition()), "", pct(w.smallRecognition()));
  row("big seen as small / small seen as big", "-", pair(u.bigSeenAsSmall, u.smallSeenAsBig), "",
      pair(w.bigSeenAsSmall, w.smallSeenAsBig));
  row("unmatched detections", "-", std::to_string(u.unmatchedDetections), "",
      std::to_string(w.unmatchedDetections));
  row("small-concentration error (sub-images: mean)", "1.74%", pct(p.subImageMeanConcentrationError),
      verdict(p.subImageMeanConcentrationError, 0.0174, false), pct(p.smallConcentrationError));
  row("index error vs visible beads, \\|M_img - M_vis\\| / M_vis (pictures: mean, max)",
      "0.87% (expected)", "-", verdict(p.meanVisibleIndexRelativeError, 0.0087, false),
      pct(p.meanVisibleIndexRelativeError) + ", " + pct(p.maxVisibleIndexRelativeError) +
          " (\\|M_img - M_vis\\| mean " + f4(p.meanVisibleIndexError) + ")");
  row("index error vs surface index (0.1 mm layer), pictures: mean", "-", "-", "",
      pct(p.meanSurfaceIndexRelativeError));
  return o.str();
}

// One row per picture: its truth, recognition and indices.
std::string tilesText(const std::vector<Tile>& tiles) {
  std::ostringstream o;
  o << "| picture | beads in the scene | visible big / small | recognition big / small | "
       "big seen as small / small as big | M_img | M_vis | \\|M_img - M_vis\\| / M_vis | "
       "M_surface (0.1 mm layer) | POV-Ray |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Tile& t : tiles) {
    const PhotoValidation& v = t.scored.table;
    o << "| `" << t.input << "` frame " << t.frameIndex << " | " << t.photo.beads.size() << " of "
      << t.frame.position_m.size() << " | " << v.whole.trueBig << " / " << v.whole.trueSmall << " | "
      << pct(v.whole.bigRecognition()) << " / " << pct(v.whole.smallRecognition()) << " | "
      << v.whole.bigSeenAsSmall << " / " << v.whole.smallSeenAsBig << " | "
      << f4(v.imageIndex.weightedLacey) << " | " << f4(v.visibleIndex.weightedLacey) << " | "
      << pct(t.scored.visibleIndexRelativeError) << " | " << f4(v.surfaceIndex.weightedLacey) << " | "
      << (t.clean.empty() ? fmt(std::round(t.photo.renderSeconds)) + " s" : "from " + t.clean) << " |\n";
  }
  return o.str();
}

// For each sweep: the first parameter at which either recognition is below 95% (or the method
// fails), and the first at which either falls more than 5 points below the sweep's clean value.
std::string breaksText(const std::vector<RobustnessPoint>& points) {
  std::ostringstream o;
  for (const auto& [effect, params] : robustnessSweeps()) {
    std::vector<const RobustnessPoint*> sweep;
    for (const RobustnessPoint& p : points) {
      if (p.effect == effect) sweep.push_back(&p);
    }
    auto first = [&](auto broken) {
      for (const RobustnessPoint* p : sweep) {
        const std::string at = p == sweep.front() ? "already at " + fmt(p->parameter) + ", the clean picture"
                                                  : "from " + fmt(p->parameter);
        if (!p->failure.empty()) return at + " (" + p->failure + ")";
        if (broken(*p)) {
          return at + " (big " + pct(p->bigRecognition) + ", small " + pct(p->smallRecognition) + ")";
        }
      }
      return "not within the sweep (up to " + fmt(params.back()) + ")";
    };
    const RobustnessPoint& clean = *sweep.front();
    o << "- " << effect << ": below 95% "
      << first([](const RobustnessPoint& p) {
           return !(p.bigRecognition >= 0.95 && p.smallRecognition >= 0.95);
         })
      << "; 5 points below its clean value "
      << first([&](const RobustnessPoint& p) {
           return !(p.bigRecognition >= clean.bigRecognition - 0.05 &&
                    p.smallRecognition >= clean.smallRecognition - 0.05);
         })
      << "\n";
  }
  return o.str();
}

const char* effectAxis(const std::string& effect) {
  if (effect == "noise") return "sensor noise sigma (gray levels)";
  if (effect == "defocus") return "defocus disc radius (px)";
  if (effect == "gradient") return "illumination gradient g (gain 1 +- g/2)";
  if (effect == "jpeg") return "JPEG quality";
  return "shutter time (ms), log";
}

void writeRobustnessFigure(const std::vector<RobustnessPoint>& points, const fs::path& path) {
  std::vector<render::ChartPanel> panels;
  for (const auto& [effect, params] : robustnessSweeps()) {
    render::ChartPanel rec, err;
    rec.title = effect + ": recognition";
    rec.x.title = err.x.title = effectAxis(effect);
    rec.x.logScale = err.x.logScale = effect == "shutter";
    rec.y.title = "recognition (%)";
    rec.y.min = 0;
    rec.y.max = 100;
    err.title = effect + ": errors";
    err.y.title = "relative error (%)";
    std::vector<double> x, big, small, idx, conc;
    for (const RobustnessPoint& p : points) {
      if (p.effect != effect) continue;
      x.push_back(p.parameter);
      big.push_back(100 * p.bigRecognition);
      small.push_back(100 * p.smallRecognition);
      idx.push_back(100 * p.visibleIndexRelativeError);
      conc.push_back(100 * p.concentrationError);
    }
    rec.series = {{"big", x, big}, {"small", x, small}, {"95%", {x.front(), x.back()}, {95, 95}}};
    rec.series[2].dashed = true;
    err.series = {{"index vs visible beads", x, idx}, {"small concentration", x, conc}};
    // Room above the curves for the legend (top right).
    double top = 1;
    for (double v : idx) top = std::isfinite(v) ? std::max(top, v) : top;
    for (double v : conc) top = std::isfinite(v) ? std::max(top, v) : top;
    err.y.min = 0;
    err.y.max = 1.45 * top;
    for (auto* s : {&rec.series[0], &rec.series[1], &err.series[0], &err.series[1]}) s->markers = true;
    rec.legendCorner = render::ChartPanel::LegendCorner::BottomLeft;
    panels.push_back(rec);
    panels.push_back(err);
  }
  render::ChartLayout layout;
  layout.columns = 2;
  layout.panelWidth_px = 640;
  layout.panelHeight_px = 360;
  layout.fontSize_px = 16;
  layout.title = "Bright-spot method on POV-Ray photos: robustness to camera effects";
  render::OffscreenContext context(layout.panelWidth_px * 2, layout.panelHeight_px);
  render::writeChartGrid(context, panels, layout, path);
}

std::string usage() {
  return "usage: drumseg photo-validate INPUT... [--frame K] [--out DIR] [--clean PNG]... [options]\n"
         "  The bright-spot method run as a user would on POV-Ray photos of frames (INPUT: a\n"
         "  run.h5 or a settled bed's .bed), scored against what the camera sees (ray cast), the\n"
         "  pictures pooled as one sample; the paper's accuracy table beside ours and robustness\n"
         "  curves (noise, defocus, illumination gradient, JPEG, motion blur).\n"
         "  --frame K     frame of each run (default: the last; a bed has one)\n"
         "  --out DIR     output folder (default out/photo_validation)\n"
         "  --clean PNG   a render made before with the same options (skips POV-Ray); once per\n"
         "                INPUT, in their order\n"
         "  --sweeps 0|1  robustness curves (default 1)\n" +
         povrayOptionsUsage();
}

// The photo of one input (POV-Ray, or the picture given), scored; its pictures written to out.
Tile makeTile(const std::string& input, long frameIndex, const std::string& clean,
              const PovrayPhotoOptions& photoOptions, const PhotoValidateOptions& options,
              const fs::path& out) {
  Tile t;
  t.input = input;
  t.clean = clean;
  t.frameIndex = frameIndex;
  t.frame = readRunFrame(input, t.frameIndex);
  t.turned = fs::path(input).extension() == ".bed";
  if (t.turned) turnAsSolidBody(t.frame, options.restingBedRpm);
  t.stem = frameStem(input, t.frameIndex);
  if (clean.empty()) {
    std::cout << "photo-validate: POV-Ray photo of " << input << " (" << t.frame.position_m.size()
              << " beads)" << std::endl;
    t.photo = renderPovrayPhoto(t.frame, photoOptions);
  } else {
    PovrayPhotoOptions o = photoOptions;
    t.photo = povrayPhotoScene(t.frame, o);
    t.photo.picture = render::readImage(clean);
    if (t.photo.picture.width != o.scene.camera.width_px || t.photo.picture.height != o.scene.camera.height_px) {
      throw std::invalid_argument("--clean: '" + clean + "' is " + std::to_string(t.photo.picture.width) + "x" +
                                  std::to_string(t.photo.picture.height) + " px, the scene's camera " +
                                  std::to_string(o.scene.camera.width_px) + "x" +
                                  std::to_string(o.scene.camera.height_px));
    }
    castVisibility(t.photo, t.frame, photoOptions);
  }
  render::writePng(t.photo.picture, out / (t.stem + "_render.png"));
  t.scored = scorePhoto(t.photo.picture, t.photo, t.frame, options);
  if (!t.scored.method.failure.empty()) {
    throw std::runtime_error("photo-validate: the method failed on the clean render of " + input + ": " +
                             t.scored.method.failure);
  }
  PhotoValidation annotated = t.scored.table;
  annotated.photo = t.photo.picture;
  render::writePng(validationFigure(annotated), out / (t.stem + "_annotated.png"));
  render::writePng(cropEnlarged(t.photo.picture, annotated.calibrationX_px,
                                annotated.calibrationY_px, 200, 120, 3),
                   out / (t.stem + "_crop.png"));
  return t;
}

// Every point of every sweep on the pooled pictures, as robustness.csv and robustness.png.
std::vector<RobustnessPoint> robustnessCurves(const std::vector<Tile>& tiles,
                                              const PhotoValidateOptions& options, const fs::path& out) {
  std::vector<PhotoTile> pictures;
  for (const Tile& t : tiles) pictures.push_back({&t.photo, &t.frame});
  std::vector<RobustnessPoint> points;
  std::ostringstream csv;
  csv << "effect,parameter,big_recognition,small_recognition,visible_index_relative_error,"
         "concentration_error,failure\n";
  for (const auto& [effect, params] : robustnessSweeps()) {
    for (double p : params) {
      points.push_back(robustnessPoint(effect, p, pictures, options));
      const RobustnessPoint& r = points.back();
      csv << analysis::csvText(effect) << ',' << fmt(p) << ',' << fmt(r.bigRecognition) << ','
          << fmt(r.smallRecognition) << ',' << fmt(r.visibleIndexRelativeError) << ','
          << fmt(r.concentrationError) << ',' << analysis::csvText(r.failure) << "\n";
      std::cout << effect << " " << fmt(p) << ": big " << pct(r.bigRecognition) << ", small "
                << pct(r.smallRecognition) << (r.failure.empty() ? "" : " " + r.failure) << std::endl;
    }
  }
  writeText(out / "robustness.csv", csv.str());
  writeRobustnessFigure(points, out / "robustness.png");
  return points;
}

// How the method was run and what the truth is, picture by picture.
std::string methodText(const std::vector<Tile>& tiles, const PhotoValidateOptions& options) {
  std::ostringstream r;
  for (const Tile& tile : tiles) {
    const PhotoValidation& t = tile.scored.table;
    int partly[2] = {0, 0};
    for (std::size_t k = 0; k < tile.photo.beads.size(); ++k) {
      partly[tile.frame.isSmall[tile.photo.beads[k]] ? 1 : 0] += tile.photo.visibility.hitPixels[k] > 0;
    }
    r << "- `" << tile.stem << "`: drum found from the rim: centre (" << f4(t.drum.centreX_px) << ", "
      << f4(t.drum.centreY_px) << "), r " << f4(t.drum.radius_px) << " px, off the camera's circle by "
      << f4(tile.scored.drumCentreError_px) << " px (centre) and " << f4(tile.scored.drumRadiusError_px)
      << " px (radius); threshold " << t.spotsUsed.threshold << " and classes " << tile.scored.method.origin
      << ": noise below "
      << t.spotsUsed.smallMinArea_px << " px, big from " << t.spotsUsed.bigMinArea_px
      << " px; truth (rays hit first over >= " << fmt(100 * options.minVisibleFraction) << "% of the disc): "
      << t.whole.trueBig << " big, " << t.whole.trueSmall << " small (any pixel hit first: " << partly[0]
      << " big, " << partly[1] << " small)"
      << (tile.turned ? "; at rest: motion blur as if turned as a solid body at " + fmt(options.restingBedRpm) + " rpm"
                      : std::string())
      << "\n";
  }
  return r.str();
}

}  // namespace

int photoValidateCommand(const std::vector<std::string>& args) {
  std::vector<std::string> cleans;
  bool sweeps = true;
  RunFrameArgs a = parseRunFrameArgs(args, "photo-validate", usage(), 64, [&](const std::string& key, const std::string& value) {
    if (key == "--clean") {
      cleans.push_back(value);
    } else if (key == "--sweeps") {
      sweeps = parseInt(key, value, 0, 1) == 1;
    } else {
      return false;
    }
    return true;
  });
  if (a.help) {
    std::cout << usage();
    return 0;
  }
  if (!cleans.empty() && cleans.size() != a.inputs.size()) {
    throw std::invalid_argument("--clean: given " + std::to_string(cleans.size()) + " times for " +
                                std::to_string(a.inputs.size()) + " inputs (once per input, in their order)");
  }
  if (std::find(args.begin(), args.end(), "--out") == args.end()) a.out = "out/photo_validation";
  fs::create_directories(a.out);
  const PhotoValidateOptions options;
  std::vector<Tile> tiles;
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    tiles.push_back(makeTile(a.inputs[i], a.frame, cleans.empty() ? "" : cleans[i], a.photo, options, a.out));
  }
  std::vector<ScoredPhoto> scores;
  for (const Tile& t : tiles) scores.push_back(t.scored);
  const PooledScore pooled = poolScores(scores, options.mixing);
  const std::vector<RobustnessPoint> points = sweeps ? robustnessCurves(tiles, options, a.out)
                                                     : std::vector<RobustnessPoint>{};
  std::ostringstream r;
  r << "# The bright-spot method on POV-Ray photos\n\n"
    << tiles.size() << " picture(s) of " << tiles.front().photo.picture.width << "x"
    << tiles.front().photo.picture.height << " px at " << fmt(a.photo.scene.camera.pxPerMetre / 1000)
    << " px/mm, pooled as one sample.\n\n## The method as a user runs it\n\n"
    << methodText(tiles, options) << "\n## Accuracy table\n\n" << tableText(pooled)
    << "\nRecognition = visible beads matched (nearest detection within one bead radius of the "
       "apparent centre, each used once) by a detection of their class. The paper's 'recognition "
       "rate' is the count rate.\n\n## Per picture\n\n" << tilesText(tiles);
  if (sweeps) {
    r << "\n## Where it breaks (recognition of either class below 95%)\n\n" << breaksText(points)
      << "\n![robustness](robustness.png)\n";
  }
  writeText(a.out / "report.md", r.str());
  std::cout << r.str();
  return 0;
}

}  // namespace drumseg::imaging
