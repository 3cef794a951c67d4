// Figures drawn by shaker_render_chart's implementation, read back from the PNG.
#include <catch2/catch.hpp>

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
