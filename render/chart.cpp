#include "render/chart.h"

#include <algorithm>
#include <limits>
#include <utility>
#include <stdexcept>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPen.h>
#include <vtkPlotArea.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "render/scene_util.h"

namespace drumseg::render {

namespace {

void validate(const ChartPanel& panel, std::size_t index) {
  const std::string where = "chart panel " + std::to_string(index) + " ('" + panel.title + "')";
  for (const Axis* a : {&panel.x, &panel.y}) {
    const bool fixed = std::isfinite(a->min) && std::isfinite(a->max);
    if (fixed && !(a->min < a->max))
      throw std::invalid_argument(where + " axis '" + a->title + "': min = " +
                                  std::to_string(a->min) + " must be below max = " +
                                  std::to_string(a->max));
    if (fixed && a->logScale && !(a->min > 0.0))
      throw std::invalid_argument(where + " axis '" + a->title + "': log axis min = " +
                                  std::to_string(a->min) + " must be positive");
  }
  for (const Series& s : panel.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument(where + " series '" + s.label + "': x has " +
                                  std::to_string(s.x.size()) + " points, y " +
                                  std::to_string(s.y.size()));
    if (!s.low.empty() || !s.high.empty()) {
      if (s.low.size() != s.x.size() || s.high.size() != s.x.size())
        throw std::invalid_argument(where + " series '" + s.label + "': band has " +
                                    std::to_string(s.low.size()) + " low and " +
                                    std::to_string(s.high.size()) + " high values for " +
                                    std::to_string(s.x.size()) + " points");
    }
    bool anyFinite = false;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      anyFinite = anyFinite || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
    if (!anyFinite)
      throw std::invalid_argument(where + " series '" + s.label + "': no finite point");
  }
}

void styleText(vtkTextProperty* p, int size_px, bool bold = false) {
  p->SetFontFamilyToArial();
  p->SetFontSize(size_px);
  p->SetColor(0.0, 0.0, 0.0);
  p->SetBold(bold);
}

// The range an axis shows: the caller's when both ends are finite; otherwise the data range
// padded by 5% on each side so that no point sits on the frame (a linear axis whose data start
// at or just above zero starts at zero), with a finite end of the caller's kept.
std::pair<double, double> axisRange(const Axis& a, const ChartPanel& panel, bool isX) {
  if (std::isfinite(a.min) && std::isfinite(a.max)) return {a.min, a.max};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto include = [&](double x, double v) {
    if (!std::isfinite(x) || !std::isfinite(v) || (a.logScale && !(v > 0.0))) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const Series& s : panel.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      include(s.x[i], isX ? s.x[i] : s.y[i]);
      if (!isX && !s.low.empty()) {  // the band is seen in full
        include(s.x[i], s.low[i]);
        include(s.x[i], s.high[i]);
      }
    }
  if (!std::isfinite(lo)) return {a.logScale ? 0.1 : 0.0, 1.0};
  if (a.logScale) {
    const double f = std::pow(hi / lo, 0.05);
    lo = std::isfinite(a.min) ? a.min : lo / std::max(f, 1.2);
    hi = std::isfinite(a.max) ? a.max : hi * std::max(f, 1.2);
    return {lo, hi};
  }
  double span = hi - lo;
  if (span <= 0.0) span = std::max(std::abs(hi), 1.0) * 0.1;
  double padLo = lo - 0.05 * span, padHi = hi + 0.05 * span;
  if (lo >= 0.0 && padLo < 0.0) padLo = 0.0;
  if (lo >= 0.0 && lo < 0.1 * span) padLo = 0.0;
  return {std::isfinite(a.min) ? a.min : padLo, std::isfinite(a.max) ? a.max : padHi};
}

void setupAxis(vtkAxis* axis, const Axis& a, const ChartPanel& panel, bool isX, int font_px) {
  axis->SetTitle(a.title);
  styleText(axis->GetTitleProperties(), font_px);
  styleText(axis->GetLabelProperties(), std::max(8, font_px * 85 / 100));
  axis->SetLogScale(a.logScale);
  const auto [lo, hi] = axisRange(a, panel, isX);
  axis->SetBehavior(vtkAxis::FIXED);
  // On a log axis VTK's SetRange takes log10 values; the unscaled range is in data units.
  if (a.logScale) axis->SetUnscaledRange(lo, hi);
  else axis->SetRange(lo, hi);
  axis->GetGridPen()->SetColor(225, 225, 225);
}

void addBand(vtkChartXY* chart, const Series& s, const Rgb& c) {
  auto table = vtkSmartPointer<vtkTable>::New();
  auto xs = vtkSmartPointer<vtkDoubleArray>::New(), lo = vtkSmartPointer<vtkDoubleArray>::New(),
       hi = vtkSmartPointer<vtkDoubleArray>::New();
  xs->SetName("x");
  lo->SetName("low");
  hi->SetName("high");
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.low[i]) && std::isfinite(s.high[i])) {
      xs->InsertNextValue(s.x[i]);
      lo->InsertNextValue(s.low[i]);
      hi->InsertNextValue(s.high[i]);
    }
  if (xs->GetNumberOfTuples() == 0) return;
  table->AddColumn(xs);
  table->AddColumn(lo);
  table->AddColumn(hi);
  auto* area = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
  area->SetInputData(table);
  area->SetInputArray(0, "x");
  area->SetInputArray(1, "low");
  area->SetInputArray(2, "high");
  area->SetColor(c.r, c.g, c.b, 60);  // translucent: overlapping bands stay readable
  area->SetLegendVisibility(false);
}

// Adds one panel's chart to the scene, filling the rectangle (scene coordinates: origin at the
// bottom left of the window, pixels).
vtkSmartPointer<vtkChartXY> addChart(vtkContextScene* scene, const ChartPanel& panel, float x0,
                                     float y0, float w, float h, int font_px) {
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  chart->SetAutoSize(false);
  chart->SetSize(vtkRectf(x0, y0, w, h));
  chart->SetTitle(panel.title);
  styleText(chart->GetTitleProperties(), font_px * 11 / 10, true);
  setupAxis(chart->GetAxis(vtkAxis::BOTTOM), panel.x, panel, true, font_px);
  setupAxis(chart->GetAxis(vtkAxis::LEFT), panel.y, panel, false, font_px);
  // Room for tick labels and axis titles.
  chart->SetBorders(font_px * 5, font_px * 4, font_px * 2, font_px * 3);

  // Bands first, so that every line and marker is drawn over them.
  int bandPalette = 0;
  for (const Series& s : panel.series) {
    const Rgb c = s.colour ? *s.colour : kSeriesPalette[bandPalette++ % kSeriesPaletteSize];
    if (s.low.empty()) continue;
    addBand(chart, s, c);
  }
  int paletteIndex = 0;
  bool anyLabel = false;
  for (const Series& s : panel.series) {
    auto table = vtkSmartPointer<vtkTable>::New();
    auto xs = vtkSmartPointer<vtkDoubleArray>::New();
    xs->SetName("x");
    auto ys = vtkSmartPointer<vtkDoubleArray>::New();
    ys->SetName(s.label.empty() ? " " : s.label.c_str());
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xs->InsertNextValue(s.x[i]);
        ys->InsertNextValue(s.y[i]);
      }
    table->AddColumn(xs);
    table->AddColumn(ys);
    const Rgb c = s.colour ? *s.colour : kSeriesPalette[paletteIndex++ % kSeriesPaletteSize];
    vtkPlot* plot = chart->AddPlot(s.line ? vtkChart::LINE : vtkChart::POINTS);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(c.r, c.g, c.b, 255);
    plot->SetWidth(static_cast<float>(s.lineWidth_px));
    plot->GetPen()->SetLineType(s.dashed ? vtkPen::DASH_LINE : vtkPen::SOLID_LINE);
    plot->SetLabel(s.label);
    plot->SetLegendVisibility(!s.label.empty());
    anyLabel = anyLabel || !s.label.empty();
    if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
      const bool showMarkers = s.markers || !s.line;
      points->SetMarkerStyle(showMarkers ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
      points->SetMarkerSize(static_cast<float>(s.markerSize_px));
    }
  }
  chart->SetShowLegend(panel.legend && anyLabel);
  if (panel.legend && anyLabel) {
    auto* legend = chart->GetLegend();
    styleText(legend->GetLabelProperties(), font_px * 9 / 10);
    using LC = ChartPanel::LegendCorner;
    const bool outside = panel.legendCorner == LC::OutsideRight;
    const bool right = outside || panel.legendCorner == LC::TopRight || panel.legendCorner == LC::BottomRight;
    const bool top = outside || panel.legendCorner == LC::TopRight || panel.legendCorner == LC::TopLeft;
    legend->SetInline(!outside);  // not inline: the chart makes room for it beside the axes
    legend->SetHorizontalAlignment(right ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
    legend->SetVerticalAlignment(top ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
    legend->GetBrush()->SetColor(255, 255, 255, 230);
  }
  scene->AddItem(chart);
  return chart;
}

PlotArea plotArea(vtkChartXY* chart, int imageHeight_px) {
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  const float* b1 = bottom->GetPoint1();
  const float* b2 = bottom->GetPoint2();
  const float* l2 = left->GetPoint2();
  PlotArea a;
  a.left_px = b1[0];
  a.right_px = b2[0];
  a.bottom_px = imageHeight_px - b1[1];
  a.top_px = imageHeight_px - l2[1];
  a.xMin = bottom->GetMinimum();
  a.xMax = bottom->GetMaximum();
  a.yMin = left->GetMinimum();
  a.yMax = left->GetMaximum();
  return a;
}

}  // namespace

std::vector<PlotArea> writeChartGrid(OffscreenContext& context, std::span<const ChartPanel> panels,
                                     const ChartLayout& layout, const std::filesystem::path& path) {
  if (panels.empty()) throw std::invalid_argument("chart grid: no panel to draw");
  for (std::size_t i = 0; i < panels.size(); ++i) validate(panels[i], i);
  const detail::PanelGrid grid =
      detail::panelGrid("chart grid", static_cast<int>(panels.size()), layout.columns,
                        layout.panelWidth_px, layout.panelHeight_px, !layout.title.empty(),
                        layout.titleBand_px);
  const int n = static_cast<int>(panels.size());
  const int columns = grid.columns, rows = grid.rows, band = grid.band_px;
  const int width = grid.width_px, height = grid.height_px;
  auto* win = context.beginFigure(width, height);

  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(win);
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  std::vector<vtkSmartPointer<vtkChartXY>> charts;
  for (int i = 0; i < n; ++i) {
    const int r = i / columns, c = i % columns;
    const float x0 = static_cast<float>(c * layout.panelWidth_px);
    const float y0 = static_cast<float>((rows - 1 - r) * layout.panelHeight_px);
    charts.push_back(addChart(view->GetScene(), panels[static_cast<std::size_t>(i)], x0, y0,
                              static_cast<float>(layout.panelWidth_px),
                              static_cast<float>(layout.panelHeight_px), layout.fontSize_px));
  }
  if (band > 0)
    detail::addText(view->GetRenderer(), layout.title, 0.5,
                    1.0 - 0.5 * band / static_cast<double>(height), std::max(12, band / 2),
                    Rgb{0, 0, 0}, detail::HAlign::Centre, detail::VAlign::Middle, true);
  context.writePng(path);
  std::vector<PlotArea> areas;
  for (auto& chart : charts) areas.push_back(plotArea(chart, height));
  win->RemoveRenderer(view->GetRenderer());
  return areas;
}

PlotArea writeChart(OffscreenContext& context, const ChartPanel& panel, int width_px,
                    int height_px, const std::filesystem::path& path, int fontSize_px) {
  ChartLayout layout;
  layout.columns = 1;
  layout.panelWidth_px = width_px;
  layout.panelHeight_px = height_px;
  layout.fontSize_px = fontSize_px;
  return writeChartGrid(context, std::span<const ChartPanel>(&panel, 1), layout, path).front();
}

}  // namespace drumseg::render
