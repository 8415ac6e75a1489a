#include "render/snapshot.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <vtkActor.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include "render/scene_util.h"

namespace drumseg::render {

namespace {

// Half of the view the drum needs, in drum radii: the rim (2% of R) and the rotation arrow
// (to 1.085 R) with a small margin.
constexpr double kDrumExtent_R = 1.11;

// Impostor fragment code. offsetVCVSOutput is the offset from the splat centre in units of the
// splat radius (the scale array), so dist2 <= 1 is the bead's disc. The shaded variant lights
// the sphere whose front hemisphere has normal (offset, sqrt(1 - dist2)) from the upper left,
// never darker than half the bead colour so that the colour stays recognisable at the edge.
constexpr const char* kSphereShaded =
    "//VTK::Color::Impl\n"
    "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (dist2 > 1.0) { discard; }\n"
    "vec3 n = vec3(offsetVCVSOutput.xy, sqrt(1.0 - dist2));\n"
    "vec3 l = normalize(vec3(-0.35, 0.45, 1.0));\n"
    "float lambert = max(dot(n, l), 0.0);\n"
    "float spec = pow(max(dot(reflect(-l, n), vec3(0.0, 0.0, 1.0)), 0.0), 30.0);\n"
    "ambientColor = ambientColor * (0.5 + 0.5 * lambert) + vec3(0.12 * spec);\n"
    "diffuseColor = vec3(0.0);\n";

constexpr const char* kSphereFlat =
    "//VTK::Color::Impl\n"
    "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (dist2 > 1.0) { discard; }\n"
    "diffuseColor = vec3(0.0);\n";

void validate(const SnapshotScene& scene) {
  const Beads& b = scene.beads;
  const std::size_t n = b.x_m.size();
  if (b.y_m.size() != n || b.radius_m.size() != n || b.species.size() != n ||
      (!b.z_m.empty() && b.z_m.size() != n))
    throw std::invalid_argument("snapshot beads: x_m, y_m, radius_m, species (and z_m if given) "
                                "must have one entry per bead; sizes " +
                                std::to_string(b.x_m.size()) + ", " + std::to_string(b.y_m.size()) +
                                ", " + std::to_string(b.radius_m.size()) + ", " +
                                std::to_string(b.species.size()) + ", " +
                                std::to_string(b.z_m.size()));
  if (!(scene.drumRadius_m > 0.0) || !std::isfinite(scene.drumRadius_m))
    throw std::invalid_argument("snapshot drumRadius_m = " + std::to_string(scene.drumRadius_m) +
                                ": must be positive and finite");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(b.radius_m[i] > 0.0) || !std::isfinite(b.radius_m[i]))
      throw std::invalid_argument("snapshot bead " + std::to_string(i) + " radius_m = " +
                                  std::to_string(b.radius_m[i]) + ": must be positive and finite");
    if (b.species[i] > 1)
      throw std::invalid_argument("snapshot bead " + std::to_string(i) + " species = " +
                                  std::to_string(b.species[i]) + ": must be 0 (big) or 1 (small)");
  }
}

int titleBand_px(int height_px, double titleFontFraction) {
  return static_cast<int>(std::lround(2.0 * titleFontFraction * height_px));
}

vtkSmartPointer<vtkActor> beadActor(const Beads& b, const SnapshotStyle& style) {
  const auto n = static_cast<vtkIdType>(b.x_m.size());
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(n);
  auto radius = vtkSmartPointer<vtkFloatArray>::New();
  radius->SetName("radius_m");
  radius->SetNumberOfTuples(n);
  auto colour = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colour->SetName("colour");
  colour->SetNumberOfComponents(3);
  colour->SetNumberOfTuples(n);
  auto* pts = static_cast<float*>(points->GetVoidPointer(0));
  auto* rad = radius->GetPointer(0);
  auto* col = colour->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i) {
    pts[3 * i + 0] = static_cast<float>(b.x_m[i]);
    pts[3 * i + 1] = static_cast<float>(b.y_m[i]);
    pts[3 * i + 2] = b.z_m.empty() ? 0.0f : static_cast<float>(b.z_m[i]);
    rad[i] = static_cast<float>(b.radius_m[i]);
    const Rgb& c = b.species[i] == 0 ? style.big : style.small;
    col[3 * i + 0] = c.r;
    col[3 * i + 1] = c.g;
    col[3 * i + 2] = c.b;
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->SetScalars(colour);

  auto mapper = vtkSmartPointer<vtkPointGaussianMapper>::New();
  mapper->SetInputData(poly);
  mapper->SetScaleArray("radius_m");
  mapper->SetScaleFactor(1.0);
  mapper->SetTriangleScale(1.0);  // the splat quad just holds the disc of one radius
  mapper->EmissiveOff();
  mapper->SetSplatShaderCode(style.shaded ? kSphereShaded : kSphereFlat);
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  detail::makeUnlit(actor);
  return actor;
}

// Fills `renderer` (a viewport of width_px x height_px) with one snapshot.
void buildSnapshot(vtkRenderer* renderer, const SnapshotScene& scene, const SnapshotStyle& style,
                   int width_px, int height_px) {
  const double R = scene.drumRadius_m;
  double bg[3];
  detail::toUnit(style.background, bg);
  renderer->SetBackground(bg);

  double zFront = 0.0, zBack = 0.0;
  for (double z : scene.beads.z_m) {
    zFront = std::max(zFront, z);
    zBack = std::min(zBack, z);
  }
  double rMax = 0.0;
  for (double r : scene.beads.radius_m) rMax = std::max(rMax, r);
  // The rim and arrow lie in front of every bead; the interior disc behind them all.
  const double zOverlay = zFront + rMax + 0.01 * R;
  const double zDisc = zBack - rMax - 0.01 * R;

  detail::addDrumDisc(renderer, R, zDisc, style.interior);
  if (!scene.beads.x_m.empty()) renderer->AddActor(beadActor(scene.beads, style));
  detail::addDrumRim(renderer, R, 0.02 * R, zOverlay, style.rim);
  if (style.rotationArrow) detail::addRotationArrow(renderer, R, zOverlay, true, style.rim);

  const SnapshotGeometry g = snapshotGeometry(R, width_px, height_px, style.titleFontFraction);
  const double halfHeight_m = 0.5 * height_px / g.pixelsPerMetre;
  // Drum centre sits g.centreY_px - height/2 pixels below the image centre.
  const double cameraY_m = (g.centreY_px - 0.5 * height_px) / g.pixelsPerMetre;
  const double cameraX_m = (0.5 * width_px - g.centreX_px) / g.pixelsPerMetre;
  detail::setFrontCamera(renderer, cameraX_m, cameraY_m, halfHeight_m);

  const int band = titleBand_px(height_px, style.titleFontFraction);
  const int font = std::max(10, static_cast<int>(std::lround(style.titleFontFraction * height_px)));
  const std::string title = snapshotTitle(scene.labels);
  if (!title.empty())
    detail::addText(renderer, title, 0.5, 1.0 - 0.5 * band / static_cast<double>(height_px), font,
                    style.text, detail::HAlign::Centre, detail::VAlign::Middle);
}

std::string formatNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::string snapshotTitle(const SnapshotLabels& labels) {
  if (!labels.title.empty()) return labels.title;
  std::string out;
  auto append = [&out](const std::string& part) {
    if (part.empty()) return;
    if (!out.empty()) out += ", ";
    out += part;
  };
  if (std::isfinite(labels.rpm))
    append(formatNumber(labels.rpm, labels.rpm == std::floor(labels.rpm) ? 0 : 1) + " rpm");
  if (!labels.volumeRatio.empty()) append("ratio " + labels.volumeRatio);
  if (std::isfinite(labels.revolution)) append("revolution " + formatNumber(labels.revolution, 1));
  append(labels.view);
  return out;
}

SnapshotGeometry snapshotGeometry(double drumRadius_m, int width_px, int height_px,
                                  double titleFontFraction) {
  const int band = titleBand_px(height_px, titleFontFraction);
  const double usableHeight_px = std::max(1, height_px - band);
  const double extent_m = 2.0 * kDrumExtent_R * drumRadius_m;
  SnapshotGeometry g;
  g.pixelsPerMetre = std::min(usableHeight_px, static_cast<double>(width_px)) / extent_m;
  g.centreX_px = 0.5 * width_px;
  g.centreY_px = band + 0.5 * usableHeight_px;
  return g;
}

SnapshotGeometry writeSnapshot(OffscreenContext& context, const SnapshotScene& scene,
                               const SnapshotStyle& style, const std::filesystem::path& path) {
  validate(scene);
  auto* win = context.beginFigure(style.width_px, style.height_px);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  win->AddRenderer(renderer);
  buildSnapshot(renderer, scene, style, style.width_px, style.height_px);
  context.writePng(path);
  win->RemoveRenderer(renderer);
  return snapshotGeometry(scene.drumRadius_m, style.width_px, style.height_px,
                          style.titleFontFraction);
}

void writeSnapshotPanels(OffscreenContext& context, std::span<const SnapshotScene> panels,
                         const PanelLayout& layout, const SnapshotStyle& style,
                         const std::filesystem::path& path) {
  if (panels.empty()) throw std::invalid_argument("snapshot panels: no panel to draw");
  for (const auto& p : panels) validate(p);
  const detail::PanelGrid grid =
      detail::panelGrid("snapshot panels", static_cast<int>(panels.size()), layout.columns,
                        layout.panelWidth_px, layout.panelHeight_px, !layout.title.empty(),
                        layout.titleBand_px);
  const int n = static_cast<int>(panels.size());
  const int columns = grid.columns, band = grid.band_px;
  const int width = grid.width_px, height = grid.height_px;
  auto* win = context.beginFigure(width, height);

  double bg[3];
  detail::toUnit(style.background, bg);
  auto base = vtkSmartPointer<vtkRenderer>::New();  // clears the whole window, holds the title
  base->SetBackground(bg);
  win->AddRenderer(base);
  if (band > 0)
    detail::addText(base, layout.title, 0.5, 1.0 - 0.5 * band / static_cast<double>(height),
                    std::max(12, band / 2), style.text, detail::HAlign::Centre,
                    detail::VAlign::Middle, true);
  for (int i = 0; i < n; ++i) {
    const int r = i / columns, c = i % columns;
    auto ren = vtkSmartPointer<vtkRenderer>::New();
    const double x0 = static_cast<double>(c * layout.panelWidth_px) / width;
    const double x1 = static_cast<double>((c + 1) * layout.panelWidth_px) / width;
    const double yTop = static_cast<double>(height - band - r * layout.panelHeight_px) / height;
    const double yBottom =
        static_cast<double>(height - band - (r + 1) * layout.panelHeight_px) / height;
    ren->SetViewport(x0, yBottom, x1, yTop);
    win->AddRenderer(ren);
    buildSnapshot(ren, panels[static_cast<std::size_t>(i)], style, layout.panelWidth_px,
                  layout.panelHeight_px);
  }
  context.writePng(path);
}

}  // namespace drumseg::render
