#pragma once
// The chart beside the box: the energy fractions E_i/E against time, up to the current frame.
// The history is accumulated from the frames the sink receives.
#include <vtkNew.h>

#include "shaker/frame.hpp"

class vtkContextActor;
class vtkRenderer;
class vtkTable;

namespace shaker::render {

class FractionChart;

// Line colours of the fractions, in order x, y, z, rotational.
inline constexpr double fraction_rgb[4][3] = {
    {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {0.12, 0.47, 0.71}, {0.58, 0.40, 0.74}};

class EnergyChart {
 public:
  explicit EnergyChart(vtkRenderer* renderer);
  ~EnergyChart();
  void begin(const RunInfo& run);
  void add(const EnergySample& energy);

 private:
  vtkRenderer* renderer_;
  bool rough_ = false;
  vtkNew<vtkTable> history_;
  vtkNew<vtkTable> equipartition_;  // the 1/3 line, spanning the times shown
  vtkNew<FractionChart> chart_;
  vtkNew<vtkContextActor> actor_;
  long samples_ = 0;
};

}  // namespace shaker::render
