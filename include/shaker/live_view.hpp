#pragma once
// The contract between `shaker view` and the render plugin's live window. The engine owns the
// system and hands the plugin a LiveSource; the plugin owns the window, its event loop and the
// keys, and asks the source to advance, to change the amplitude and to start again.
#include <atomic>
#include <filesystem>
#include <string>

#include "shaker/frame.hpp"

namespace shaker {

class LiveSource {
 public:
  virtual ~LiveSource() = default;
  // What the window draws: sphere count, box side, amplitude, boundaries.
  virtual RunInfo info() const = 0;
  // Advances by `cycles` (0: stays) and returns the current instant; the spans stay valid until
  // the next call.
  virtual Frame advance(double cycles) = 0;
  // Multiplies the amplitude by `factor` (from 0, a step up starts at the scene's amplitude or
  // 0.25 sigma). Returns the new amplitude in sigma.
  virtual double change_amplitude(double factor) = 0;
  // Back to the scene's initial state and amplitude.
  virtual void reset() = 0;
};

struct LiveViewOptions {
  int width = 1280, height = 720;
  std::string colormap = "viridis";
  std::string energy_frame = "lab";
  bool chart = true;
  double cycles_per_second = 0.5;   // simulated cycles per second of wall time
  double frames_per_second = 30;
  std::filesystem::path screenshot_stem = "shaker-view";  // key s writes STEM_NNN.png
  double quit_after_seconds = 0;    // > 0: close by itself (tests, demos)
  const std::atomic<bool>* stop = nullptr;  // once set (Ctrl-C, SIGTERM), the window closes
};

}  // namespace shaker

extern "C" {
// Opens the window on $DISPLAY and runs its event loop until the user closes it (q, Escape or
// the window's close button). False with a message in *error when there is no usable display.
bool shaker_render_live_view(shaker::LiveSource* source, const shaker::LiveViewOptions* options,
                             std::string* error);
}
