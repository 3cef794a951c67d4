#pragma once
// PNGs read back with vtkPNGReader, for checking pixels.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace shaker::render_test {

// A PNG read back with vtkPNGReader, rows from the top.
struct Image {
  int width = 0, height = 0, components = 0;
  std::vector<std::uint8_t> data;  // row-major from the top
  const std::uint8_t* at(int x, int y) const { return &data[(static_cast<std::size_t>(y) * width + x) * components]; }
};
Image read_png(const std::filesystem::path& png);

// Pixels within `tolerance` (per channel, 0..255) of `rgb` (0..1).
long count_colour(const Image& image, const double rgb[3], int tolerance);
// Mean column of such pixels (-1 when there are none).
double mean_column_of_colour(const Image& image, const double rgb[3], int tolerance);

}  // namespace shaker::render_test
