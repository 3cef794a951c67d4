#include "png_readback.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkDataArray.h>

namespace shaker::render_test {

Image read_png(const std::filesystem::path& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  auto* pixels = reader->GetOutput();
  int dimensions[3];
  pixels->GetDimensions(dimensions);
  Image image;
  image.width = dimensions[0];
  image.height = dimensions[1];
  image.components = pixels->GetNumberOfScalarComponents();
  image.data.resize(static_cast<std::size_t>(image.width) * image.height * image.components);
  auto* raw = static_cast<const std::uint8_t*>(pixels->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(image.width) * image.components;
  for (int y = 0; y < image.height; ++y)  // VTK stores the bottom row first
    std::copy_n(raw + (image.height - 1 - y) * row, row, image.data.begin() + y * row);
  return image;
}

namespace {
bool near(const std::uint8_t* pixel, const double rgb[3], int tolerance) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(pixel[k] - static_cast<int>(std::lround(rgb[k] * 255))) > tolerance) return false;
  return true;
}
}  // namespace

long count_colour(const Image& image, const double rgb[3], int tolerance) {
  long count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += near(image.at(x, y), rgb, tolerance);
  return count;
}

double mean_column_of_colour(const Image& image, const double rgb[3], int tolerance) {
  double sum = 0;
  long count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (near(image.at(x, y), rgb, tolerance)) sum += x, ++count;
  return count ? sum / count : -1;
}

}  // namespace shaker::render_test
