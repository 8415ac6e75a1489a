// `drumseg photo-scenes BED_1_3.bed BED_1_2.bed [--out DIR] [--threads N]`: the scene table of
// docs/photo_validation.md. Each look of scene_looks.h photographed by POV-Ray (a picture whose
// DIR/<stem>.pov is unchanged is read back from DIR/<stem>_clean.png instead of rendered again),
// both methods run on it as a user runs them (runMethodAsUser: the drum from the rim, nothing
// handed over from the render), scored against what the camera sees, and the free surface of
// both against the ruler's angle on the frame's own beads. Writes DIR/scene_table.md and .csv,
// and DIR/<stem>_<method>.png (detections; missed or misclassified visible beads in yellow).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

#include "study/config/usage_error.h"
#include "render/image_io.h"
#include "render/povray_render.h"
#include "study/analysis/csv.h"
#include "study/analysis/repose.h"
#include "study/imaging/cli_args.h"
#include "study/imaging/photo_surface.h"
#include "study/imaging/photo_validate.h"
#include "study/imaging/povray_command.h"
#include "study/imaging/scene_looks.h"
#include "study/imaging/visibility.h"

namespace drumseg::imaging {

namespace {

namespace fs = std::filesystem;

std::string pct(double f) {
  if (!std::isfinite(f)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f%%", 100 * f);
  return b;
}
std::string deg(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One method's score on one look.
struct MethodScore {
  ScoredPhoto scored;
  std::string drumFinderFailure;  // set: the rim finder failed and the drum was given
  double angle_deg = NAN;
  double seconds = 0;
};

// Recognition of the default method's detections against other truths: the visible-share rule
// (a bead counts as visible when rays hit it first over this share of its disc) and the match
// radius (x the bead's radius), each swept with the other at its default (0.5, 1.0).
// matchRadiusFactor 0: a detection recognises the visible bead whose pixels it lies on (the ray
// cast's first hit at the detection's pixel), as a person checking a marked photo would judge it.
struct TruthSweepPoint {
  double minVisibleFraction = 0.5, matchRadiusFactor = 1.0;
  int visibleBig = 0, visibleSmall = 0;
  double big = 0, small = 0;
};
// Recognition of the beads whose visible share lies in [lo, hi), matched as the table matches
// (visible share >= 0.5, within one radius): where in the visible layer the misses are.
struct VisibleBand {
  double lo = 0, hi = 0;
  int big = 0, small = 0, recognisedBig = 0, recognisedSmall = 0;
};
const double kBandEdges[] = {0.5, 0.75, 0.9, 1.01};
const double kVisibleShares[] = {0.25, 0.5, 0.75, 0.9};
const double kMatchRadii[] = {1.0, 1.5};

struct LookResult {
  std::vector<TruthSweepPoint> truthSweep;  // the default method's, on clean looks
  std::vector<VisibleBand> bands;           // the same
  SceneLook look;
  int visibleBig = 0, visibleSmall = 0;
  double trueAngle_deg = NAN;
  double renderSeconds = 0;  // 0: read back
  MethodScore method[2];     // bright-spot, bead-body
};

// The clean POV-Ray picture of a look: rendered, or read back when its scene is unchanged.
render::Image cleanPicture(const std::string& stem, const PovrayPhoto& scene,
                           const PovrayPhotoOptions& options, const fs::path& out, double& seconds) {
  const fs::path pov = out / (stem + ".pov"), png = out / (stem + "_clean.png");
  if (fs::exists(pov) && fs::exists(png) && readText(pov) == scene.sceneText) {
    render::Image image = render::readImage(png);
    if (image.width == options.run.width_px && image.height == options.run.height_px) return image;
  }
  std::cout << "photo-scenes: POV-Ray " << stem << " (" << scene.beads.size() << " beads, "
            << options.run.width_px << "x" << options.run.height_px << " px)" << std::endl;
  const auto start = std::chrono::steady_clock::now();
  render::Image image = render::renderPovray(scene.sceneText, options.run);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  render::writePng(image, png);
  writeText(pov, scene.sceneText);
  return image;
}

LookResult scoreLook(const SceneLook& look, const BedFrame& bed, const fs::path& out, int threads,
                     std::map<std::string, render::Image>& renders) {
  LookResult r;
  r.look = look;
  const BedFrame frame = lookFrame(bed, look);
  PovrayPhotoOptions options = look.photo;
  options.run.threads = threads;
  PovrayPhoto photo = povrayPhotoScene(frame, options);
  const std::string key = look.renderOf.empty() ? look.stem : look.renderOf;
  if (!renders.count(key)) renders[key] = cleanPicture(key, photo, options, out, r.renderSeconds);
  photo.picture = renders[key];
  castVisibility(photo, frame, options);
  render::Image picture = look.gray ? grayPicture(photo.picture) : photo.picture;
  if (look.effects.shutter_s > 0 || look.effects.noiseSigma > 0 || look.effects.defocusRadius_px > 0 ||
      look.effects.jpegQuality > 0 || look.effects.illuminationGradient > 0 || look.effects.vignette > 0) {
    picture = applyCameraEffects(picture, look.effects,
                                 look.effects.shutter_s > 0 ? imageVelocity(photo, frame)
                                                            : std::vector<Eigen::Vector2f>{});
  }
  std::vector<Eigen::Vector2d> xy;
  for (const Eigen::Vector3d& p : frame.position_m) xy.emplace_back(p.x(), p.y());
  r.trueAngle_deg = analysis::reposeAngle(xy, frame.diameter_m, frame.drumRadius_m,
                                          analysis::reposeParamsForDrum(frame.drumRadius_m)).angle_deg;
  for (int m = 0; m < 2; ++m) {
    PhotoValidateOptions o;
    o.method = m == 0 ? PhotoMethod::BrightSpot : PhotoMethod::BeadBody;
    o.mixing.drumRadius_m = frame.drumRadius_m;
    const auto start = std::chrono::steady_clock::now();
    MethodScore& s = r.method[m];
    s.scored = scorePhoto(picture, photo, frame, o);
    if (!s.scored.method.failure.empty()) {
      // What a user does when the rim finder fails: give --drum (here the camera's own circle,
      // the rim's inner edge through the plate); the table says so.
      s.drumFinderFailure = s.scored.method.failure;
      const auto& p = photo.rays.projection;
      const Eigen::Vector2d rim = apparentPixel(photo.rays, {frame.drumRadius_m, 0.0, photo.rays.plateInnerZ_m});
      o.givenDrum = DrumCircle{p.centreX_px, p.centreY_px, rim.x() - p.centreX_px};
      s.scored = scorePhoto(picture, photo, frame, o);
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!s.scored.method.failure.empty()) continue;
    s.angle_deg = photoFreeSurface(s.scored.table.detections, s.scored.table.drum, o.mixing).angle_deg;
    PhotoValidation annotated = s.scored.table;
    annotated.photo = picture;
    annotated.subImageCorners.clear();
    const render::Image figure = validationFigure(annotated);
    render::writePng(figure, out / (look.stem + "_" + methodName(o.method) + ".png"));
    // A 200 x 120 px window of the bed below the drum centre, 3x (the docs' crops), of the
    // annotated picture and of the picture itself.
    const double k = picture.height / 600.0;
    const int cx = static_cast<int>(std::lround(s.scored.table.drum.centreX_px - 100 * k));
    const int cy = static_cast<int>(std::lround(s.scored.table.drum.centreY_px + 90 * k));
    const int cw = static_cast<int>(200 * k), ch = static_cast<int>(120 * k);
    render::writePng(cropEnlarged(figure, cx, cy, cw, ch, 3),
                     out / (look.stem + "_" + methodName(o.method) + "_crop.png"));
    if (m == 0)
      render::writePng(cropEnlarged(picture, cx, cy, cw, ch, 3), out / (look.stem + "_crop.png"));
    r.visibleBig = s.scored.table.whole.trueBig;
    r.visibleSmall = s.scored.table.whole.trueSmall;
    if (look.clean && o.method == defaultPhotoMethod(!look.gray)) {
      auto point = [&](double share, double radius) {
        std::vector<TrueBead> beads = visibleBeads(photo, frame, share);
        const std::vector<int> match = matchDetections(beads, s.scored.table.detections, radius,
                                                       picture.width, picture.height);
        const RecognitionCounts c = countInWindow(beads, s.scored.table.detections, match, 0, 0,
                                                  picture.width, picture.height);
        r.truthSweep.push_back(
            {share, radius, c.trueBig, c.trueSmall, c.bigRecognition(), c.smallRecognition()});
      };
      for (double share : kVisibleShares) point(share, 1.0);
      for (double radius : kMatchRadii)
        if (radius != 1.0) point(0.5, radius);
      // By visible share, matched as the table matches.
      {
        std::vector<TrueBead> beads = visibleBeads(photo, frame, 0.5);
        std::vector<double> share;
        for (std::size_t k = 0; k < photo.beads.size(); ++k) {
          if (photo.visibility.visible(k, 0.5))
            share.push_back(photo.visibility.visibleFraction(k));
        }
        const auto& dets = s.scored.table.detections;
        matchDetections(beads, dets, 1.0, picture.width, picture.height);
        for (std::size_t e = 0; e + 1 < std::size(kBandEdges); ++e) {
          VisibleBand band{kBandEdges[e], kBandEdges[e + 1]};
          for (std::size_t b = 0; b < beads.size(); ++b) {
            if (share[b] < band.lo || share[b] >= band.hi) continue;
            const bool ok =
                beads[b].match >= 0 && (dets[static_cast<std::size_t>(beads[b].match)].beadClass ==
                                        BeadClass::Small) == beads[b].small;
            (beads[b].small ? band.small : band.big)++;
            (beads[b].small ? band.recognisedSmall : band.recognisedBig) += ok ? 1 : 0;
          }
          r.bands.push_back(band);
        }
      }
      // On the bead's visible pixels.
      {
        std::vector<TrueBead> beads;
        std::vector<int> trueOf(photo.beads.size(), -1);
        for (const TrueBead& b : visibleBeads(photo, frame, 0.5)) beads.push_back(b);
        for (std::size_t k = 0, n = 0; k < photo.beads.size(); ++k) {
          if (photo.visibility.visible(k, 0.5)) trueOf[k] = static_cast<int>(n++);
        }
        const auto& dets = s.scored.table.detections;
        std::vector<int> match(dets.size(), -1);
        const Visibility& v = photo.visibility;
        for (std::size_t d = 0; d < dets.size(); ++d) {
          const int x = static_cast<int>(std::floor(dets[d].x_px)),
                    y = static_cast<int>(std::floor(dets[d].y_px));
          if (x < 0 || y < 0 || x >= v.width_px || y >= v.height_px) continue;
          const int k = v.firstHit[static_cast<std::size_t>(y) * v.width_px + x];
          if (k < 0 || trueOf[static_cast<std::size_t>(k)] < 0) continue;
          const int b = trueOf[static_cast<std::size_t>(k)];
          // One detection per bead: the one nearest its apparent centre.
          if (beads[b].match >= 0) {
            const Detection& o = dets[static_cast<std::size_t>(beads[b].match)];
            if (std::hypot(o.x_px - beads[b].x_px, o.y_px - beads[b].y_px) <=
                std::hypot(dets[d].x_px - beads[b].x_px, dets[d].y_px - beads[b].y_px))
              continue;
            match[static_cast<std::size_t>(beads[b].match)] = -1;
          }
          beads[b].match = static_cast<int>(d);
          match[d] = b;
        }
        const RecognitionCounts c =
            countInWindow(beads, dets, match, 0, 0, picture.width, picture.height);
        r.truthSweep.push_back(
            {0.5, 0.0, c.trueBig, c.trueSmall, c.bigRecognition(), c.smallRecognition()});
      }
    }
  }
  return r;
}

bool meetsGoal(const MethodScore& s) {
  const RecognitionCounts& w = s.scored.table.whole;
  return s.scored.method.failure.empty() && w.bigRecognition() >= 0.99 && w.smallRecognition() >= 0.99 &&
         s.scored.visibleIndexRelativeError <= 0.02;
}

// The goal, for the method `drumseg photo` runs by default on the look's picture.
std::string goalCell(const LookResult& r) {
  if (!r.look.clean) return "(camera effect)";
  if (r.look.pxPerMm() < 5.7) return "(below 5.7 px/mm)";
  const PhotoMethod m = defaultPhotoMethod(!r.look.gray);
  const MethodScore& s = r.method[m == PhotoMethod::BrightSpot ? 0 : 1];
  if (meetsGoal(s)) return methodName(m) + ": meets";
  if (!s.scored.method.failure.empty()) return methodName(m) + " misses: " + s.scored.method.failure;
  const RecognitionCounts& w = s.scored.table.whole;
  std::ostringstream o;
  o << methodName(m) << " misses: ";
  if (w.bigRecognition() < 0.99) o << "big " << pct(0.99 - w.bigRecognition()) << " short, ";
  if (w.smallRecognition() < 0.99) o << "small " << pct(0.99 - w.smallRecognition()) << " short, ";
  if (s.scored.visibleIndexRelativeError > 0.02) o << "index " << pct(s.scored.visibleIndexRelativeError - 0.02) << " over";
  std::string t = o.str();
  if (t.size() >= 2 && t.substr(t.size() - 2) == ", ") t.resize(t.size() - 2);
  return t;
}

std::string pair(const MethodScore s[2], const std::function<std::string(const MethodScore&)>& f) {
  auto one = [&](const MethodScore& m) { return m.scored.method.failure.empty() ? f(m) : std::string("failed"); };
  return one(s[0]) + " \\| " + one(s[1]);
}

std::string tableText(const std::vector<LookResult>& results) {
  std::ostringstream o;
  o << "Each cell: bright-spot \\| bead-body.\n\n"
       "| look | visible big / small | recognition big | recognition small | false detections | "
       "small-conc. error | index error \\|M_img - M_vis\\| / M_vis | repose angle photo (truth) | "
       "goal (the default method, clean, >= 5.7 px/mm) |\n|---|---|---|---|---|---|---|---|---|\n";
  o << "| paper (19 sub-images of real photos; count rates, not matches) | 1540 / 5234 | 99.55% | 99.29% | - | "
       "1.74% | 0.87% | - | - |\n";
  for (const LookResult& r : results) {
    const auto& m = r.method;
    o << "| " << r.look.label << " | " << r.visibleBig << " / " << r.visibleSmall << " | "
      << pair(m, [](const MethodScore& s) { return pct(s.scored.table.whole.bigRecognition()); }) << " | "
      << pair(m, [](const MethodScore& s) { return pct(s.scored.table.whole.smallRecognition()); }) << " | "
      << pair(m, [](const MethodScore& s) { return std::to_string(s.scored.table.whole.unmatchedDetections); }) << " | "
      << pair(m, [](const MethodScore& s) { return pct(s.scored.table.smallConcentrationError); }) << " | "
      << pair(m, [](const MethodScore& s) { return pct(s.scored.visibleIndexRelativeError); }) << " | "
      << pair(m, [](const MethodScore& s) { return deg(s.angle_deg); }) << " (" << deg(r.trueAngle_deg) << ") | "
      << goalCell(r)
      << (r.method[0].drumFinderFailure.empty() && r.method[1].drumFinderFailure.empty()
              ? ""
              : " (the rim finder failed: drum given as --drum)")
      << " |\n";
  }
  return o.str();
}

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// The index measures beside the relative error of M (photo_validate.h, validation.h).
std::string indexTableText(const std::vector<LookResult>& results) {
  std::ostringstream o;
  o << "Each method cell: bright-spot \\| bead-body.\n\n"
       "| look | M_vis | shuffled floor (mean +- sd) | \\|M_img - M_vis\\| | \\|M_img - M_vis\\| / "
       "M_vis | "
       "cell conc. error, mean \\|c_img - c_vis\\| / c_vis | cell conc. error, rms (units of M) | "
       "sub-image conc. error (19 x 150 px) |\n|---|---|---|---|---|---|---|---|\n";
  for (const LookResult& r : results) {
    const auto& m = r.method;
    const MethodScore& any = m[1].scored.method.failure.empty() ? m[1] : m[0];
    o << "| " << r.look.label << " | " << num(any.scored.table.visibleIndex.weightedLacey, 4)
      << " | " << num(any.scored.shuffledIndexMean, 4) << " +- "
      << num(any.scored.shuffledIndexSd, 4) << " | "
      << pair(m, [](const MethodScore& s) { return num(s.scored.table.visibleIndexError, 4); })
      << " | "
      << pair(m, [](const MethodScore& s) { return pct(s.scored.visibleIndexRelativeError); })
      << " | " << pair(m, [](const MethodScore& s) { return pct(s.scored.cells.meanRelative); })
      << " | " << pair(m, [](const MethodScore& s) { return num(s.scored.cells.rms, 4); }) << " | "
      << pair(m,
              [](const MethodScore& s) {
                return pct(s.scored.table.subImageMeanConcentrationError);
              })
      << " |\n";
  }
  return o.str();
}

// The default method's recognition against other truth rules, on the clean looks.
std::string truthSweepText(const std::vector<LookResult>& results) {
  std::ostringstream o;
  o << "| look (default method) | visible share >= | match within x radius | visible big / small | "
       "recognition big | recognition small |\n|---|---|---|---|---|---|\n";
  for (const LookResult& r : results) {
    for (const TruthSweepPoint& p : r.truthSweep) {
      o << "| " << r.look.label << " (" << methodName(defaultPhotoMethod(!r.look.gray)) << ") | "
        << num(p.minVisibleFraction, 2) << " | "
        << (p.matchRadiusFactor > 0 ? num(p.matchRadiusFactor, 1)
                                    : std::string("on its visible pixels"))
        << " | " << p.visibleBig << " / " << p.visibleSmall << " | " << pct(p.big) << " | "
        << pct(p.small) << " |\n";
    }
  }
  return o.str();
}

std::string bandText(const std::vector<LookResult>& results) {
  std::ostringstream o;
  o << "| look (default method) | visible share | big: visible, recognised | small: visible, "
       "recognised |\n"
       "|---|---|---|---|\n";
  for (const LookResult& r : results) {
    for (const VisibleBand& b : r.bands) {
      o << "| " << r.look.label << " | " << num(b.lo, 2) << " - "
        << (b.hi > 1 ? std::string("1") : num(b.hi, 2)) << " | " << b.big << ", "
        << pct(b.big > 0 ? double(b.recognisedBig) / b.big : NAN) << " | " << b.small << ", "
        << pct(b.small > 0 ? double(b.recognisedSmall) / b.small : NAN) << " |\n";
    }
  }
  return o.str();
}

std::string csvText(const std::vector<LookResult>& results) {
  std::ostringstream o;
  o << "look,label,px_per_mm,clean,visible_big,visible_small,method,big_recognition,small_"
       "recognition,"
       "big_seen_as_small,small_seen_as_big,unmatched_detections,small_concentration_error,"
       "image_index,visible_index,index_relative_error,repose_angle_deg,true_repose_angle_deg,"
       "ambiguous_share,warnings,origin,failure,drum_finder_failure,index_error,shuffled_index_"
       "mean,"
       "shuffled_index_sd,cell_concentration_error,cell_concentration_rms,cells,"
       "subimage_concentration_error\n";
  for (const LookResult& r : results) {
    for (const MethodScore& s : r.method) {
      const RecognitionCounts& w = s.scored.table.whole;
      o << analysis::csvText(r.look.stem) << ',' << analysis::csvText(r.look.label) << ','
        << fmt(r.look.pxPerMm()) << ',' << (r.look.clean ? 1 : 0) << ',' << r.visibleBig << ','
        << r.visibleSmall << ',' << methodName(s.scored.method.method) << ','
        << fmt(w.bigRecognition()) << ',' << fmt(w.smallRecognition()) << ',' << w.bigSeenAsSmall
        << ',' << w.smallSeenAsBig << ',' << w.unmatchedDetections << ','
        << fmt(s.scored.table.smallConcentrationError) << ','
        << fmt(s.scored.table.imageIndex.weightedLacey) << ','
        << fmt(s.scored.table.visibleIndex.weightedLacey) << ','
        << fmt(s.scored.visibleIndexRelativeError) << ',' << fmt(s.angle_deg) << ','
        << fmt(r.trueAngle_deg) << ',' << fmt(s.scored.method.check.ambiguousShare) << ','
        << s.scored.method.check.warnings.size() << ',' << analysis::csvText(s.scored.method.origin)
        << ',' << analysis::csvText(s.scored.method.failure) << ','
        << analysis::csvText(s.drumFinderFailure) << ',' << fmt(s.scored.table.visibleIndexError)
        << ',' << fmt(s.scored.shuffledIndexMean) << ',' << fmt(s.scored.shuffledIndexSd) << ','
        << fmt(s.scored.cells.meanRelative) << ',' << fmt(s.scored.cells.rms) << ','
        << s.scored.cells.cells << ',' << fmt(s.scored.table.subImageMeanConcentrationError)
        << '\n';
    }
  }
  return o.str();
}

std::string usage() {
  return "usage: drumseg photo-scenes BED_1_3 BED_1_2 [--out DIR] [--threads N]\n"
         "  The scene table of docs/photo_validation.md: both methods (bright-spot, bead-body)\n"
         "  on POV-Ray photos of two settled beds (volume ratios 1/3 and 1/2; .bed files or\n"
         "  run.h5) in the looks of study/imaging/scene_looks.h, scored against what the camera\n"
         "  sees; the free surface of each against the ruler's angle on the frame's beads.\n"
         "  --out DIR     output folder (default out/photo_scenes); unchanged scenes are read\n"
         "                back from DIR/<look>_clean.png instead of rendered again\n"
         "  --threads N   POV-Ray threads (default 2)\n";
}

}  // namespace

int photoScenesCommand(const std::vector<std::string>& args) {
  std::vector<std::string> inputs;
  fs::path out = "out/photo_scenes";
  int threads = 2;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << usage();
      return 0;
    }
    if (a.rfind("--", 0) != 0) {
      inputs.push_back(a);
      continue;
    }
    if (i + 1 >= args.size()) throw study::optionWithoutValue(a, usage());
    const std::string& v = args[++i];
    if (a == "--out") out = v;
    else if (a == "--threads") threads = parseInt(a, v, 1, 512);
    else throw study::unknownOption(a);
  }
  if (inputs.size() != 2)
    throw study::UsageError("give two beds (volume ratio 1/3, then 1/2), not " + std::to_string(inputs.size()) +
                            " inputs");
  if (!render::povrayAvailable()) throw std::runtime_error("drumseg photo-scenes: povray is not installed");
  fs::create_directories(out);
  std::vector<BedFrame> beds;
  for (const std::string& in : inputs) {
    long frame = -1;
    beds.push_back(readRunFrame(in, frame));
  }
  std::map<std::string, render::Image> renders;
  std::vector<LookResult> results;
  const auto start = std::chrono::steady_clock::now();
  for (const SceneLook& look : sceneLooks(beds[0].drumLength_m)) {
    results.push_back(scoreLook(look, beds[static_cast<std::size_t>(look.bed)], out, threads, renders));
    const LookResult& r = results.back();
    std::cout << "photo-scenes: " << look.stem << ": visible " << r.visibleBig << " / " << r.visibleSmall;
    for (const MethodScore& s : r.method) {
      std::cout << "; " << methodName(s.scored.method.method) << " "
                << pct(s.scored.table.whole.bigRecognition()) << " / " << pct(s.scored.table.whole.smallRecognition())
                << ", index " << pct(s.scored.visibleIndexRelativeError) << ", angle " << deg(s.angle_deg)
                << (s.scored.method.failure.empty() ? "" : " (" + s.scored.method.failure + ")");
    }
    std::cout << "; true angle " << deg(r.trueAngle_deg) << std::endl;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream md;
  md << "# Both methods on POV-Ray scenes of a " << fmt(2000 * beds[0].drumRadius_m)
     << " mm drum\n\n"
     << tableText(results) << "\n"
     << results.size() << " looks in " << fmt(std::round(seconds))
     << " s (POV-Ray included).\n\n## The index, measured three ways\n\n"
     << indexTableText(results)
     << "\n## The default method against other truth rules (clean looks)\n\n"
     << truthSweepText(results)
     << "\n## The default method's recognition by visible share (clean looks)\n\n"
     << bandText(results);
  writeText(out / "scene_table.md", md.str());
  writeText(out / "scene_table.csv", csvText(results));
  std::cout << md.str();
  return 0;
}

}  // namespace drumseg::imaging
