#pragma once
// Named colour maps for the sphere energies, as VTK colour transfer functions.
#include <array>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkColorTransferFunction;

namespace shaker::render {

// The names make_colormap accepts.
std::vector<std::string> colormap_names();

// A colour map over [low, high] (values outside are clamped to the end colours), or nullptr
// with `error` set for an unknown name.
vtkSmartPointer<vtkColorTransferFunction> make_colormap(const std::string& name, double low,
                                                        double high, std::string& error);

}  // namespace shaker::render
