#include "energy_chart.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <vtkObjectFactory.h>

#include "fonts.hpp"

namespace shaker::render {

// vtkChartXY rescales its plots' cached points only after it has painted them, so that a growing
// history is drawn with the previous frame's scaling; this lets the sink rescale first.
class FractionChart : public vtkChartXY {
 public:
  static FractionChart* New();
  vtkTypeMacro(FractionChart, vtkChartXY);
  void rescale_plots() { RecalculatePlotTransforms(); }
};
vtkStandardNewMacro(FractionChart);

namespace {

void add_column(vtkTable* table, const char* name) {
  vtkNew<vtkDoubleArray> column;
  column->SetName(name);
  table->AddColumn(column);
}

}  // namespace

EnergyChart::EnergyChart(vtkRenderer* renderer) : renderer_(renderer) {
  renderer_->SetBackground(0.97, 0.97, 0.97);
  actor_->GetScene()->AddItem(chart_);
  actor_->GetScene()->SetRenderer(renderer_);
  renderer_->AddActor(actor_);

  chart_->SetTitle("energy fractions");
  use_dejavu(chart_->GetTitleProperties(), 20);
  chart_->SetShowLegend(true);
  chart_->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart_->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  use_dejavu(chart_->GetLegend()->GetLabelProperties(), 15);
  chart_->GetLegend()->GetBrush()->SetColorF(1, 1, 1, 0.8);

  auto* y_axis = chart_->GetAxis(vtkAxis::LEFT);
  y_axis->SetTitle("E_i / E");
  y_axis->SetBehavior(vtkAxis::FIXED);
  y_axis->SetRange(0.0, 1.0);
  auto* x_axis = chart_->GetAxis(vtkAxis::BOTTOM);
  x_axis->SetTitle("time (cycles)");
  x_axis->SetBehavior(vtkAxis::FIXED);
  for (vtkAxis* axis : {x_axis, y_axis}) {
    use_dejavu(axis->GetTitleProperties(), 16);
    use_dejavu(axis->GetLabelProperties(), 14);
  }
}

EnergyChart::~EnergyChart() = default;

void EnergyChart::begin(const RunInfo& run) {
  rough_ = run.rough;
  add_column(history_, "time");
  add_column(history_, "E_xx / E");
  add_column(history_, "E_yy / E");
  add_column(history_, "E_zz / E");
  if (rough_) add_column(history_, "E_rot / E");
  add_column(equipartition_, "time");
  add_column(equipartition_, "1/3");
  equipartition_->SetNumberOfRows(2);

  vtkPlot* third = chart_->AddPlot(vtkChart::LINE);
  third->SetInputData(equipartition_, 0, 1);
  third->SetColor(0.55, 0.55, 0.55);
  third->SetWidth(1.5);
  third->GetPen()->SetLineType(vtkPen::DASH_LINE);
  third->SetLabel("1/3");

  const int fractions = rough_ ? 4 : 3;
  for (int i = 0; i < fractions; ++i) {
    vtkPlot* line = chart_->AddPlot(vtkChart::LINE);
    line->SetInputData(history_, 0, i + 1);
    line->SetColor(fraction_rgb[i][0], fraction_rgb[i][1], fraction_rgb[i][2]);
    line->SetWidth(2.5);
  }
}

void EnergyChart::add(const EnergySample& energy) {
  // Columns grow by InsertNextValue: vtkTable::SetNumberOfRows does not keep the old rows.
  auto column = [](vtkTable* table, int i) { return vtkDoubleArray::SafeDownCast(table->GetColumn(i)); };
  const double total = energy.total();
  const double parts[4] = {energy.lab.x(), energy.lab.y(), energy.lab.z(), energy.rot.sum()};
  const int fractions = rough_ ? 4 : 3;
  auto append = [&] {
    column(history_, 0)->InsertNextValue(energy.time);
    for (int i = 0; i < fractions; ++i) column(history_, i + 1)->InsertNextValue(total > 0 ? parts[i] / total : 0.0);
  };
  // A line needs two points: the first sample goes in twice, and the second replaces the copy.
  if (samples_ == 1) {
    column(history_, 0)->SetValue(1, energy.time);
    for (int i = 0; i < fractions; ++i) column(history_, i + 1)->SetValue(1, total > 0 ? parts[i] / total : 0.0);
  } else {
    append();
    if (samples_ == 0) append();
  }
  ++samples_;
  for (vtkIdType i = 0; i < history_->GetNumberOfColumns(); ++i) history_->GetColumn(i)->Modified();
  history_->Modified();
  const double first = column(history_, 0)->GetValue(0);
  // An axis needs a span: a first frame alone gets a sliver of a cycle.
  const double last = energy.time > first ? energy.time : first + 1e-3;
  if (samples_ == 1) column(history_, 0)->SetValue(1, last);
  column(equipartition_, 0)->SetValue(0, first);
  column(equipartition_, 0)->SetValue(1, last);
  column(equipartition_, 1)->SetValue(0, 1.0 / 3.0);
  column(equipartition_, 1)->SetValue(1, 1.0 / 3.0);
  equipartition_->GetColumn(0)->Modified();
  equipartition_->GetColumn(1)->Modified();
  equipartition_->Modified();
  // The axes are set here: the chart's own autoscaling lags one frame behind growing tables.
  chart_->GetAxis(vtkAxis::BOTTOM)->SetRange(first, last);
  chart_->rescale_plots();
}

}  // namespace shaker::render
