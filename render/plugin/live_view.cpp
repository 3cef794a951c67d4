// The live window of `shaker view` (include/shaker/live_view.hpp): VTK's own X window with an
// interactor, the frame scene and the energy-fraction chart of the headless sink, redrawn on a
// timer while the engine's LiveSource advances. The mouse moves the camera (VTK's trackball);
// the keys are ours: space pauses, + and - change the amplitude, r resets, s saves a picture,
// q or Escape closes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include "energy_chart.hpp"
#include "fonts.hpp"
#include "frame_scene.hpp"
#include "frame_writers.hpp"
#include "render_sink.hpp"
#include "shaker/live_view.hpp"

// X last: its macros (Success, None, Status) break Eigen and VTK headers.
#include <GL/glx.h>
#include <X11/Xlib.h>

namespace shaker::render {
namespace {

constexpr double chart_share = 0.4;      // of the width, as in the headless frames
constexpr double amplitude_step = 1.25;  // + multiplies the amplitude by this, - divides

// An open X display with GLX, or the reason there is none. VTK aborts the process when it
// cannot open a display, so this is settled before any window exists.
Display* open_display(std::string& why) {
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name) {
    why = "DISPLAY is not set";
    return nullptr;
  }
  Display* display = XOpenDisplay(nullptr);
  if (!display) {
    why = std::string("cannot open the X display '") + name + "'";
    return nullptr;
  }
  int major = 0, minor = 0, opcode = 0, event = 0, error = 0;
  if (!XQueryExtension(display, "GLX", &opcode, &event, &error) || !glXQueryVersion(display, &major, &minor) ||
      major * 100 + minor < 103) {
    XCloseDisplay(display);
    why = std::string("the X display '") + name + "' has no GLX 1.3";
    return nullptr;
  }
  return display;
}

class LiveWindow;

// VTK's trackball camera for the mouse; every key goes to the window's own handler instead of
// VTK's defaults (which would, e.g., turn the spheres to wireframe on w or quit on e).
class LiveKeys : public vtkInteractorStyleTrackballCamera {
 public:
  static LiveKeys* New();
  vtkTypeMacro(LiveKeys, vtkInteractorStyleTrackballCamera);
  void OnKeyPress() override;
  void OnChar() override {}
  LiveWindow* owner = nullptr;
};
vtkStandardNewMacro(LiveKeys);

class LiveWindow {
 public:
  LiveWindow(LiveSource& source, const LiveViewOptions& options, Display* display)
      : source_(source), options_(options) {
    render_options_.width = options.width;
    render_options_.height = options.height;
    render_options_.colormap = options.colormap;
    render_options_.energy_frame = options.energy_frame;
    render_options_.chart = options.chart;
    window_->SetDisplayId(display);
    window_->SetSize(options.width, options.height);
    window_->SetWindowName("shaker view");
    window_->SetMultiSamples(0);
    window_->AddRenderer(scene_renderer_);
    if (options.chart) {
      scene_renderer_->SetViewport(0, 0, 1 - chart_share, 1);
      chart_renderer_->SetViewport(1 - chart_share, 0, 1, 1);
      window_->AddRenderer(chart_renderer_);
    }
    use_dejavu(keys_text_->GetTextProperty(), 16, 0.95, 0.95, 0.95);
    keys_text_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    keys_text_->GetPositionCoordinate()->SetValue(0.02, 0.02);
    build_scene(false);
    build_chart();

    style_->owner = this;
    interactor_->SetRenderWindow(window_);
    interactor_->SetInteractorStyle(style_);
    interactor_->Initialize();
    timer_->SetCallback(&LiveWindow::on_timer);
    timer_->SetClientData(this);
    interactor_->AddObserver(vtkCommand::TimerEvent, timer_);
    interactor_->CreateRepeatingTimer(static_cast<unsigned long>(std::lround(1000.0 / options.frames_per_second)));
  }

  ~LiveWindow() {
    interactor_->SetInteractorStyle(nullptr);
    chart_.reset();
    scene_.reset();
    window_->Finalize();
  }

  void run() {
    started_ = std::chrono::steady_clock::now();
    show(source_.advance(0));
    interactor_->Start();
  }

  void key(const std::string& keysym) {
    if (keysym == "space") {
      paused_ = !paused_;
      std::printf("%s at t = %.6g\n", paused_ ? "paused" : "running", last_time_);
    } else if (keysym == "plus" || keysym == "equal" || keysym == "KP_Add") {
      change_amplitude(amplitude_step);
    } else if (keysym == "minus" || keysym == "underscore" || keysym == "KP_Subtract") {
      change_amplitude(1 / amplitude_step);
    } else if (keysym == "r" || keysym == "R") {
      source_.reset();
      build_scene(false);
      build_chart();
    } else if (keysym == "s" || keysym == "S") {
      screenshot();
      return;
    } else if (keysym == "q" || keysym == "Q" || keysym == "Escape") {
      interactor_->TerminateApp();
      return;
    } else {
      return;
    }
    std::fflush(stdout);
    show(source_.advance(0));
  }

 private:
  static void on_timer(vtkObject*, unsigned long, void* self, void*) {
    auto* window = static_cast<LiveWindow*>(self);
    try {
      window->tick();
    } catch (const std::exception& failure) {
      // The engine refused to go on (e.g. inelastic collapse): say so and stop advancing.
      std::fprintf(stderr, "view: %s (paused)\n", failure.what());
      window->paused_ = true;
    }
  }

  void tick() {
    const bool stopped = options_.stop && options_.stop->load();
    if (stopped || (options_.quit_after_seconds > 0 &&
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() >
                        options_.quit_after_seconds)) {
      interactor_->TerminateApp();
      return;
    }
    if (paused_) return;
    show(source_.advance(options_.cycles_per_second / options_.frames_per_second));
  }

  void change_amplitude(double factor) {
    lambda_ = source_.change_amplitude(factor);
    build_scene(true);  // the rails that show the stroke follow the amplitude
  }

  // The 3D half for the source's current system; keeps the user's camera when asked.
  void build_scene(bool keep_camera) {
    vtkNew<vtkCamera> camera;
    camera->DeepCopy(scene_renderer_->GetActiveCamera());
    scene_renderer_->RemoveAllViewProps();
    scene_.reset();
    scene_ = std::make_unique<FrameScene>(scene_renderer_, render_options_);
    info_ = source_.info();
    lambda_ = info_.lambda;
    scene_->begin(info_);
    if (keep_camera) scene_renderer_->GetActiveCamera()->DeepCopy(camera);
    scene_renderer_->AddActor2D(keys_text_);
  }

  void build_chart() {
    if (!options_.chart) return;
    chart_renderer_->RemoveAllViewProps();
    chart_.reset();
    chart_ = std::make_unique<EnergyChart>(chart_renderer_);
    chart_->begin(info_);
    last_charted_ = -1;  // a chart without a sample is an error to VTK: the next show() adds one
  }

  void show(const Frame& frame) {
    last_time_ = frame.time;
    scene_->show(frame);
    if (chart_ && frame.time > last_charted_) {
      chart_->add(frame.energy);
      last_charted_ = frame.time;
    }
    char text[256];
    std::snprintf(text, sizeof text,
                  "lambda = %.4g sigma   %s\nspace pause   + - amplitude   r reset   s screenshot   q quit", lambda_,
                  paused_ ? "[paused]" : "[running]");
    keys_text_->SetInput(text);
    window_->Render();
  }

  void screenshot() {
    char name[32];
    std::snprintf(name, sizeof name, "_%03d.png", screenshots_++);
    const std::filesystem::path png = options_.screenshot_stem.string() + name;
    try {
      write_window_png(window_, png);
      std::printf("screenshot %s at t = %.6g, lambda = %.6g sigma\n", png.c_str(), last_time_, lambda_);
    } catch (const std::exception& failure) {
      std::printf("screenshot failed: %s\n", failure.what());
    }
    std::fflush(stdout);
  }

  LiveSource& source_;
  LiveViewOptions options_;
  RenderOptions render_options_;
  RunInfo info_;
  vtkNew<vtkRenderWindow> window_;
  vtkNew<vtkRenderWindowInteractor> interactor_;
  vtkNew<LiveKeys> style_;
  vtkNew<vtkCallbackCommand> timer_;
  vtkNew<vtkRenderer> scene_renderer_, chart_renderer_;
  vtkNew<vtkTextActor> keys_text_;
  std::unique_ptr<FrameScene> scene_;
  std::unique_ptr<EnergyChart> chart_;
  std::chrono::steady_clock::time_point started_;
  bool paused_ = false;
  double lambda_ = 0, last_time_ = 0, last_charted_ = -1;

  int screenshots_ = 0;
};

void LiveKeys::OnKeyPress() {
  if (owner && Interactor && Interactor->GetKeySym()) owner->key(Interactor->GetKeySym());
}

}  // namespace
}  // namespace shaker::render

extern "C" __attribute__((visibility("default"))) bool shaker_render_live_view(shaker::LiveSource* source,
                                                                             const shaker::LiveViewOptions* options,
                                                                             std::string* error) {
  std::string message;
  Display* display = nullptr;
  try {
    shaker::RenderOptions check;
    if (options) {
      check.colormap = options->colormap;
      check.energy_frame = options->energy_frame;
    }
    if (!source || !options) {
      message = "no source or no options";
    } else if (message = shaker::render::check_render_options(check); message.empty()) {
      display = shaker::render::open_display(message);
      if (display) {
        {
          shaker::render::LiveWindow window(*source, *options, display);
          window.run();
        }
        XCloseDisplay(display);
        return true;
      }
    }
  } catch (const std::exception& failure) {
    message = failure.what();
  } catch (...) {
    message = "unknown failure in the live view";
  }
  if (display) XCloseDisplay(display);
  if (error) *error = "no live view: " + message;
  return false;
}
