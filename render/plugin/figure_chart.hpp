#pragma once
// The paper's figures: VTK charts rendered straight to PNG.
#include <array>
#include <filesystem>
#include <span>
#include <string>

#include "shaker/render_plugin.hpp"

namespace shaker::render {

// The colour of series i (cycled): lines and markers of one series share it.
std::array<double, 3> series_rgb(std::size_t i);

// Draws `spec` into a PNG of spec.width x spec.height with the GL backend `gl`.
// False with `error` on failure.
bool render_figure(const ChartSpec& spec, const std::filesystem::path& png, const std::string& gl,
                   std::string& error);

// Several charts in one PNG, `columns` to a row, each in a cell as big as the biggest panel
// asks (figure 11: the distributions beside the rms speed against time).
bool render_figure_grid(std::span<const ChartSpec> panels, int columns, const std::filesystem::path& png,
                        const std::string& gl, std::string& error);

}  // namespace shaker::render
