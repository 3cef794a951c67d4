// Colour maps as control points on [0, 1], interpolated in RGB (Moreland's diverging space
// for coolwarm). Perceptually uniform maps first: energies are read off the colours.
#include "colormap.hpp"

#include <vtkColorTransferFunction.h>

namespace shaker::render {
namespace {

struct ControlPoint {
  double t, r, g, b;
};

// Samples of matplotlib's viridis and inferno (public domain data) at 1/8 steps.
const std::vector<ControlPoint> viridis = {
    {0.000, 0.267004, 0.004874, 0.329415}, {0.125, 0.282623, 0.140926, 0.457517},
    {0.250, 0.229739, 0.322361, 0.545706}, {0.375, 0.172719, 0.448791, 0.557885},
    {0.500, 0.127568, 0.566949, 0.550556}, {0.625, 0.157851, 0.683765, 0.501686},
    {0.750, 0.369214, 0.788888, 0.382914}, {0.875, 0.678489, 0.863742, 0.189503},
    {1.000, 0.993248, 0.906157, 0.143936}};
const std::vector<ControlPoint> inferno = {
    {0.000, 0.001462, 0.000466, 0.013866}, {0.125, 0.156270, 0.044559, 0.325338},
    {0.250, 0.341500, 0.062325, 0.429425}, {0.375, 0.527960, 0.133488, 0.411667},
    {0.500, 0.735683, 0.215906, 0.330245}, {0.625, 0.878001, 0.343381, 0.193589},
    {0.750, 0.978422, 0.557937, 0.034931}, {0.875, 0.973381, 0.773819, 0.228751},
    {1.000, 0.988362, 0.998364, 0.644924}};
const std::vector<ControlPoint> jet = {{0.000, 0.0, 0.0, 0.5}, {0.125, 0.0, 0.0, 1.0},
                                       {0.375, 0.0, 1.0, 1.0}, {0.625, 1.0, 1.0, 0.0},
                                       {0.875, 1.0, 0.0, 0.0}, {1.000, 0.5, 0.0, 0.0}};
const std::vector<ControlPoint> gray = {{0.0, 0.1, 0.1, 0.1}, {1.0, 1.0, 1.0, 1.0}};
const std::vector<ControlPoint> coolwarm = {{0.0, 0.230, 0.299, 0.754}, {1.0, 0.706, 0.016, 0.150}};

const std::vector<ControlPoint>* control_points(const std::string& name) {
  if (name == "viridis") return &viridis;
  if (name == "inferno") return &inferno;
  if (name == "jet") return &jet;
  if (name == "gray") return &gray;
  if (name == "coolwarm") return &coolwarm;
  return nullptr;
}

}  // namespace

std::vector<std::string> colormap_names() { return {"viridis", "inferno", "coolwarm", "jet", "gray"}; }

vtkSmartPointer<vtkColorTransferFunction> make_colormap(const std::string& name, double low,
                                                        double high, std::string& error) {
  const auto* points = control_points(name);
  if (!points) {
    error = "unknown colour map '" + name + "' (choose viridis, inferno, coolwarm, jet or gray)";
    return nullptr;
  }
  if (!(high > low)) high = low + 1;  // a degenerate range still maps every value somewhere
  auto map = vtkSmartPointer<vtkColorTransferFunction>::New();
  if (name == "coolwarm") map->SetColorSpaceToDiverging();
  for (const auto& p : *points) map->AddRGBPoint(low + p.t * (high - low), p.r, p.g, p.b);
  map->ClampingOn();
  return map;
}

}  // namespace shaker::render
