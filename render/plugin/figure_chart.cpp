#include "figure_chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "fonts.hpp"
#include "frame_writers.hpp"
#include "gl_context.hpp"

namespace shaker::render {
namespace {

// Tableau's ten categorical colours: distinct, and distinct again in grey print.
constexpr double palette[10][3] = {
    {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
    {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
    {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};

vtkSmartPointer<vtkTable> two_columns(const std::string& x_name, const std::string& y_name) {
  auto table = vtkSmartPointer<vtkTable>::New();
  for (const auto& name : {x_name, y_name}) {
    vtkNew<vtkDoubleArray> column;
    column->SetName(name.c_str());
    table->AddColumn(column);
  }
  return table;
}

// Error bars as one polyline broken by NaN rows (VTK's line plot skips non-finite points):
// a vertical bar and two short caps per point.
vtkSmartPointer<vtkTable> error_bar_table(const Series& series, bool log_x, double cap) {
  auto table = two_columns("x", series.label + " error");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto* xs = vtkDoubleArray::SafeDownCast(table->GetColumn(0));
  auto* ys = vtkDoubleArray::SafeDownCast(table->GetColumn(1));
  auto row = [&](double x, double y) {
    xs->InsertNextValue(x);
    ys->InsertNextValue(y);
  };
  const std::size_t n = std::min({series.x.size(), series.y.size(), series.yerr.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const double x = series.x[i], low = series.y[i] - series.yerr[i], high = series.y[i] + series.yerr[i];
    const double left = log_x ? x / cap : x - cap, right = log_x ? x * cap : x + cap;
    row(x, low), row(x, high), row(nan, nan);
    row(left, low), row(right, low), row(nan, nan);
    row(left, high), row(right, high), row(nan, nan);
  }
  return table;
}

// Puts the legend in the corner of the plot area that the data leave emptiest.
void place_legend(vtkChartXY* chart, const ChartSpec& spec) {
  auto fraction = [](vtkAxis* axis, double value, bool log) {
    double low = axis->GetMinimum(), high = axis->GetMaximum();
    if (log) {
      if (value <= 0) return -1.0;
      value = std::log10(value);
      if (!axis->GetLogScaleActive()) low = std::log10(std::max(low, 1e-300)), high = std::log10(std::max(high, 1e-300));
    }
    return high > low ? (value - low) / (high - low) : 0.5;
  };
  // Corners: 0 top right, 1 top left, 2 bottom right, 3 bottom left; a legend covers about
  // 40% of the width and 30% of the height.
  long crowd[4] = {0, 0, 0, 0};
  for (const auto& series : spec.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      const double fx = fraction(chart->GetAxis(vtkAxis::BOTTOM), series.x[i], spec.log_x);
      const double fy = fraction(chart->GetAxis(vtkAxis::LEFT), series.y[i], spec.log_y);
      const bool top = fy > 0.70, bottom = fy < 0.30, right = fx > 0.60, left = fx < 0.40;
      const long weight = series.line ? 1 : 4;  // hiding a measured point is worse than a curve
      crowd[0] += (top && right) * weight;
      crowd[1] += (top && left) * weight;
      crowd[2] += (bottom && right) * weight;
      crowd[3] += (bottom && left) * weight;
    }
  }
  const int best = static_cast<int>(std::min_element(crowd, crowd + 4) - crowd);
  chart->GetLegend()->SetHorizontalAlignment(best % 2 == 0 ? vtkChartLegend::RIGHT : vtkChartLegend::LEFT);
  chart->GetLegend()->SetVerticalAlignment(best < 2 ? vtkChartLegend::TOP : vtkChartLegend::BOTTOM);
}

// Fixes an axis to the data's range plus a margin of 4% a side (in decades on a log axis), so
// that no marker or error bar sits on the frame; VTK's automatic range fits the data exactly.
void fit_axis(vtkAxis* axis, const std::vector<double>& values, bool log) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (double v : values)
    if (std::isfinite(v) && (!log || v > 0)) low = std::min(low, v), high = std::max(high, v);
  if (!(low <= high)) return;  // no data: leave VTK's default
  if (log) {
    const double a = std::log10(low), b = std::log10(high), margin = b > a ? 0.04 * (b - a) : 0.1;
    low = std::pow(10.0, a - margin), high = std::pow(10.0, b + margin);
  } else {
    const double margin = high > low ? 0.04 * (high - low) : std::max(0.1 * std::abs(low), 0.5);
    low -= margin, high += margin;
  }
  axis->SetBehavior(vtkAxis::FIXED);
  axis->SetUnscaledRange(low, high);
}

}  // namespace

std::array<double, 3> series_rgb(std::size_t i) {
  const auto& c = palette[i % 10];
  return {c[0], c[1], c[2]};
}

namespace {

std::string check_chart(const ChartSpec& spec) {
  if (spec.width < 16 || spec.height < 16)
    return "chart size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " is too small";
  for (const auto& series : spec.series)
    if (series.x.size() != series.y.size() || (!series.yerr.empty() && series.yerr.size() != series.y.size()))
      return "series '" + series.label + "': x, y and yerr must have the same length";
  return {};
}

// One chart in its own renderer (a viewport of the figure's window).
struct Panel {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkChartXY> chart;
  vtkNew<vtkContextActor> actor;
  std::vector<vtkSmartPointer<vtkTable>> tables;  // the chart keeps no reference to its data
};

void build_panel(Panel& panel, const ChartSpec& spec) {
  auto* chart = panel.chart.GetPointer();
  panel.renderer->SetBackground(1, 1, 1);
  panel.actor->GetScene()->AddItem(chart);
  panel.actor->GetScene()->SetRenderer(panel.renderer);
  panel.renderer->AddActor(panel.actor);

  chart->SetTitle(spec.title);
  use_dejavu(chart->GetTitleProperties(), 24);
  auto* x_axis = chart->GetAxis(vtkAxis::BOTTOM);
  auto* y_axis = chart->GetAxis(vtkAxis::LEFT);
  x_axis->SetTitle(spec.x_title);
  y_axis->SetTitle(spec.y_title);
  x_axis->SetLogScale(spec.log_x);
  y_axis->SetLogScale(spec.log_y);
  for (vtkAxis* axis : {x_axis, y_axis}) {
    use_dejavu(axis->GetTitleProperties(), 20);
    use_dejavu(axis->GetLabelProperties(), 17);
    axis->GetGridPen()->SetColorF(0.88, 0.88, 0.88);
  }
  chart->SetShowLegend(!spec.series.empty());
  use_dejavu(chart->GetLegend()->GetLabelProperties(), 17);
  chart->GetLegend()->GetBrush()->SetColorF(1, 1, 1, 0.85);

  // Caps 0.6% of the x span wide (a factor on a log axis).
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (const auto& series : spec.series)
    for (double x : series.x)
      if (std::isfinite(x) && (!spec.log_x || x > 0)) x_min = std::min(x_min, x), x_max = std::max(x_max, x);
  const double span = x_max > x_min ? (spec.log_x ? std::log10(x_max / x_min) : x_max - x_min) : 1.0;
  const double cap = spec.log_x ? std::pow(10.0, 0.006 * span) : 0.006 * span;
  std::vector<double> xs, ys;
  for (const auto& series : spec.series) {
    xs.insert(xs.end(), series.x.begin(), series.x.end());
    for (std::size_t k = 0; k < series.y.size(); ++k) {
      const double e = k < series.yerr.size() ? series.yerr[k] : 0.0;
      ys.push_back(series.y[k] - e);
      ys.push_back(series.y[k] + e);
    }
  }
  fit_axis(x_axis, xs, spec.log_x);
  fit_axis(y_axis, ys, spec.log_y);

  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const Series& series = spec.series[i];
    const auto rgb = series_rgb(i);
    auto table = two_columns("x", series.label);
    table->SetNumberOfRows(static_cast<vtkIdType>(series.x.size()));
    for (std::size_t k = 0; k < series.x.size(); ++k) {
      table->SetValue(static_cast<vtkIdType>(k), 0, series.x[k]);
      table->SetValue(static_cast<vtkIdType>(k), 1, series.y[k]);
    }
    panel.tables.push_back(table);
    if (!series.yerr.empty()) {
      auto bars = error_bar_table(series, spec.log_x, cap);
      panel.tables.push_back(bars);
      vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
      plot->SetInputData(bars, 0, 1);
      plot->SetColor(rgb[0], rgb[1], rgb[2]);
      plot->SetWidth(1.5);
      plot->SetLegendVisibility(false);
      if (auto* points = vtkPlotPoints::SafeDownCast(plot)) points->SetMarkerStyle(vtkPlotPoints::NONE);
    }
    vtkPlot* plot = chart->AddPlot(series.line ? vtkChart::LINE : vtkChart::POINTS);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(rgb[0], rgb[1], rgb[2]);
    plot->SetLabel(series.label);
    auto* points = vtkPlotPoints::SafeDownCast(plot);
    if (series.line) {
      plot->SetWidth(3.0);
      if (points) points->SetMarkerStyle(vtkPlotPoints::NONE);
    } else if (points) {
      points->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      points->SetMarkerSize(11);
    }
  }
}

}  // namespace

bool render_figure(const ChartSpec& spec, const std::filesystem::path& png, const std::string& gl,
                   std::string& error) {
  return render_figure_grid({&spec, 1}, 1, png, gl, error);
}

bool render_figure_grid(std::span<const ChartSpec> panels, int columns, const std::filesystem::path& png,
                        const std::string& gl, std::string& error) {
  if (panels.empty()) {
    error = "a figure needs at least one chart";
    return false;
  }
  for (const auto& spec : panels) {
    error = check_chart(spec);
    if (!error.empty()) return false;
  }
  columns = std::clamp(columns, 1, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  int cell_width = 0, cell_height = 0;  // every cell as big as the biggest panel asks
  for (const auto& spec : panels) cell_width = std::max(cell_width, spec.width), cell_height = std::max(cell_height, spec.height);
  auto context = make_gl_context(gl, cell_width * columns, cell_height * rows, error);
  if (!context) return false;

  std::vector<std::unique_ptr<Panel>> built;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    auto panel = std::make_unique<Panel>();
    build_panel(*panel, panels[i]);
    const int column = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
    panel->renderer->SetViewport(static_cast<double>(column) / columns, 1.0 - static_cast<double>(row + 1) / rows,
                                 static_cast<double>(column + 1) / columns, 1.0 - static_cast<double>(row) / rows);
    context->window()->AddRenderer(panel->renderer);
    built.push_back(std::move(panel));
  }
  // Twice: the chart rescales its plots' cached points only after painting them once, and the
  // axes' ranges, known after the first, decide the legends' corners.
  context->window()->Render();
  for (std::size_t i = 0; i < panels.size(); ++i) place_legend(built[i]->chart, panels[i]);
  context->window()->Render();
  bool written = true;
  try {
    write_window_png(context->window(), png);
  } catch (const std::exception& failure) {
    error = failure.what();
    written = false;
  }
  for (auto& panel : built) context->window()->RemoveRenderer(panel->renderer);
  return written;
}

}  // namespace shaker::render
