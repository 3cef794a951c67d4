// Figures drawn by shaker_render_chart's implementation, read back from the PNG.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "figure_chart.hpp"
#include "png_readback.hpp"
#include "synthetic_frames.hpp"

using namespace shaker;
using namespace shaker::render_test;

namespace {

ChartSpec maxwell_boltzmann_figure() {
  ChartSpec spec;
  spec.title = "velocity distribution [run 16]";
  spec.x_title = "v_x / v_rms";
  spec.y_title = "probability density";
  Series theory{"Maxwell-Boltzmann", {}, {}, {}, true};
  Series simulation{"simulation", {}, {}, {}, false};
  Series wider{"theory, T x 2", {}, {}, {}, true};
  for (int i = -40; i <= 40; ++i) {
    const double v = i / 10.0;
    theory.x.push_back(v);
    theory.y.push_back(std::exp(-0.5 * v * v) / std::sqrt(2 * M_PI));
    wider.x.push_back(v);
    wider.y.push_back(std::exp(-0.25 * v * v) / std::sqrt(4 * M_PI));
  }
  for (int i = -12; i <= 12; ++i) {
    const double v = i / 4.0;
    simulation.x.push_back(v);
    simulation.y.push_back(std::exp(-0.5 * v * v) / std::sqrt(2 * M_PI) * (1 + 0.05 * std::sin(3 * v)));
    simulation.yerr.push_back(0.012);
  }
  spec.series = {theory, simulation, wider};
  return spec;
}

}  // namespace

TEST_CASE("a chart PNG shows each series in its colour", "[chart]") {
  const auto out = output_dir("chart");
  const ChartSpec spec = maxwell_boltzmann_figure();
  std::string error;
  const auto png = out / "maxwell_boltzmann.png";
  REQUIRE(render::render_figure(spec, png, "egl", error));
  const Image image = read_png(png);
  CHECK(image.width == spec.width);
  CHECK(image.height == spec.height);
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto rgb = render::series_rgb(i);
    INFO("series " << spec.series[i].label);
    CHECK(count_colour(image, rgb.data(), 12) > 150);
  }
  // and a palette colour no series uses is not there: the count above is not of anything
  CHECK(count_colour(image, render::series_rgb(spec.series.size()).data(), 12) < 20);
}

TEST_CASE("a chart on log axes with error bars renders", "[chart]") {
  const auto out = output_dir("chart_log");
  ChartSpec spec;
  spec.title = "Gamma against lambda / Lambda";
  spec.x_title = "lambda / Lambda";
  spec.y_title = "Gamma";
  spec.log_x = true;
  Series runs{"simulation", {0.01, 0.03, 0.1, 0.3, 1, 3, 10}, {0.2, 0.3, 0.45, 0.62, 0.8, 0.9, 0.95},
              {0.02, 0.02, 0.03, 0.03, 0.02, 0.02, 0.01}, false};
  Series fit{"fit", {}, {}, {}, true};
  for (int i = 0; i <= 60; ++i) {
    const double x = std::pow(10.0, -2 + i / 20.0);
    fit.x.push_back(x);
    fit.y.push_back(1 - 0.8 / (1 + 2 * std::sqrt(x)));
  }
  spec.series = {runs, fit};
  std::string error;
  REQUIRE(render::render_figure(spec, out / "gamma.png", "egl", error));
  const Image image = read_png(out / "gamma.png");
  for (std::size_t i = 0; i < spec.series.size(); ++i)
    CHECK(count_colour(image, render::series_rgb(i).data(), 12) > 100);
}

TEST_CASE("a chart with mismatched series is refused with a message", "[chart]") {
  ChartSpec spec;
  spec.series = {Series{"broken", {1, 2, 3}, {1, 2}, {}, true}};
  std::string error;
  CHECK_FALSE(render::render_figure(spec, output_dir("chart_bad") / "bad.png", "egl", error));
  CHECK(error.find("broken") != std::string::npos);
}

TEST_CASE("several charts share one PNG, side by side", "[chart]") {
  const auto out = output_dir("chart_grid");
  ChartSpec distributions = maxwell_boltzmann_figure();
  distributions.width = 700;
  distributions.height = 500;
  ChartSpec rms;
  rms.title = "rms speed";
  rms.x_title = "time (cycles)";
  rms.y_title = "v_rms / (sigma omega)";
  rms.width = 600;
  rms.height = 500;
  Series speed{"run 16", {}, {}, {}, true};
  for (int i = 0; i <= 100; ++i) speed.x.push_back(i), speed.y.push_back(8 - 3 * std::exp(-i / 20.0));
  rms.series = {speed};
  const ChartSpec panels[2] = {distributions, rms};
  std::string error;
  const auto png = out / "fig11_like.png";
  REQUIRE(render::render_figure_grid(panels, 2, png, "egl", error));
  const Image image = read_png(png);
  CHECK(image.width == 2 * 700);  // each cell as big as the biggest panel
  CHECK(image.height == 500);
  // The left panel's three series are in its half; the right panel's line in the other.
  auto count_in = [&](const std::array<double, 3>& rgb, int x0, int x1) {
    long count = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = x0; x < x1; ++x) {
        const auto* p = image.at(x, y);
        bool near = true;
        for (int k = 0; k < 3; ++k) near = near && std::abs(p[k] - std::lround(rgb[k] * 255)) <= 12;
        count += near;
      }
    return count;
  };
  CHECK(count_in(render::series_rgb(1), 0, 700) > 150);    // the simulation markers, left
  CHECK(count_in(render::series_rgb(1), 700, 1400) < 20);  // and not on the right
  CHECK(count_in(render::series_rgb(0), 700, 1400) > 150); // the rms line, right
}
