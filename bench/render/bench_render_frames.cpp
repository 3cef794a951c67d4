// Milliseconds per frame of the render sink at 10^3, 10^4, 10^5 spheres (1280x720 by default),
// split into what a frame costs: drawing it (scene update + render + reading the pixels back)
// and writing it (the same plus PNG encoding and the file). Synthetic frames, no engine.
// Usage: bench_render_frames [--gl egl|x] [--size WxH] [--no-chart] [--frames K] [N ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include "render_sink.hpp"
#include "synthetic_frames.hpp"

using namespace shaker;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  RenderOptions options;
  int frames = 20;
  std::vector<int> counts;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &options.width, &options.height);
    } else if (argument == "--gl" && i + 1 < argc) {
      options.gl = argv[++i];
    } else if (argument == "--no-chart") {
      options.chart = false;
    } else if (argument == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else {
      counts.push_back(std::atoi(argv[i]));
    }
  }
  if (counts.empty()) counts = {1000, 10000, 100000};

  std::printf("%dx%d, gl %s, chart %s, %d frames each, ms per frame\n", options.width, options.height,
              options.gl.c_str(), options.chart ? "on" : "off", frames);
  std::printf("%10s %12s %12s\n", "spheres", "draw+read", "with PNG");
  for (int n : counts) {
    const double density = 0.3;  // a moderately dense gas: side L = (N / rho)^(1/3)
    render_test::SyntheticRun synthetic(n, std::cbrt(n / density), 0.5 * std::cbrt(n / density));
    options.frames_dir = render_test::output_dir("frames_" + std::to_string(n));
    std::string error;
    auto sink = render::RenderSink::create(options, error);
    if (!sink) {
      std::fprintf(stderr, "no render sink: %s\n", error.c_str());
      return 1;
    }
    sink->begin(synthetic.run);
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(sink->window());
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();
    // Drawing alone: scene update, render, pixels read back (which waits for the drawing).
    std::vector<double> draw;
    long index = 0;
    for (int k = 0; k < frames + 2; ++k) {  // the first two compile shaders and warm caches
      const auto start = Clock::now();
      sink->render_only(synthetic.frame(index, index / 25.0));
      ++index;
      grab->Modified();
      grab->Update();
      if (k >= 2) draw.push_back(milliseconds_since(start));
    }
    // Writing: what a run pays per frame, PNG encoding (on the sink's worker thread) included,
    // as the wall time of `frames` writes and the end() that waits for the last PNG.
    sink->write(synthetic.frame(index, index / 25.0));
    ++index;
    const auto start = Clock::now();
    for (int k = 0; k < frames; ++k, ++index) sink->write(synthetic.frame(index, index / 25.0));
    sink->end();
    const double write = milliseconds_since(start) / frames;
    if (n == counts.front()) std::printf("# %s\n", sink->renderer().c_str());  // which GL drew
    std::printf("%10d %12.1f %12.1f\n", n, median(draw), write);
  }
  return 0;
}
