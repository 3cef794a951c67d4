#pragma once
// The frame sink of the plugin: one render window, the 3D scene and, beside it, the
// energy-fraction chart; each frame it receives becomes a PNG (and optionally a .vtp), and the
// PNGs become movie.mp4 at the end.
#include <memory>
#include <optional>
#include <string>

#include <vtkNew.h>

#include "shaker/frame.hpp"
#include "shaker/render_plugin.hpp"

class vtkRenderer;
class vtkRenderWindow;

namespace shaker::render {

class GlContext;
class FrameScene;
class EnergyChart;
class PvdCollection;
class PngPipeline;

// Empty when the options are usable, else what is wrong with them.
std::string check_render_options(const RenderOptions& options);

class RenderSink final : public FrameSink {
 public:
  // Makes the GL context; nullptr and `error` when the options are wrong or no backend works.
  static std::unique_ptr<RenderSink> create(const RenderOptions& options, std::string& error);
  ~RenderSink() override;

  void begin(const RunInfo& run) override;
  void write(const Frame& frame) override;   // throws std::runtime_error when a file cannot be written
  void end() override;                       // throws std::runtime_error when the movie fails

  std::string backend() const;
  std::string renderer() const;  // the GL that draws
  const std::filesystem::path& frames_dir() const { return frames_dir_; }
  // Draws `frame` into the window without writing anything (for benchmarks).
  void render_only(const Frame& frame);
  vtkRenderWindow* window() const;

 private:
  RenderSink(const RenderOptions& options, std::unique_ptr<GlContext> context);

  RenderOptions options_;
  std::unique_ptr<GlContext> context_;
  vtkNew<vtkRenderer> scene_renderer_, chart_renderer_;
  std::unique_ptr<FrameScene> scene_;
  std::unique_ptr<EnergyChart> chart_;
  std::unique_ptr<PvdCollection> pvd_;
  std::unique_ptr<PngPipeline> png_;
  RunInfo run_;
  bool begun_ = false;
  std::filesystem::path frames_dir_;
  std::optional<long> first_index_;
  long frames_written_ = 0;
};

}  // namespace shaker::render
