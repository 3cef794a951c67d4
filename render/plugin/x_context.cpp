// The `x` backend: VTK's own X window, for a real display or Xvfb. VTK aborts the process when
// it cannot open a display, so the display is opened here first and handed to the window.
#include <cstdlib>

#include <GL/glx.h>
#include <X11/Xlib.h>

#include <vtkNew.h>
#include <vtkRenderWindow.h>

#include "gl_context.hpp"

namespace shaker::render {
namespace {

class XContext final : public GlContext {
 public:
  XContext(Display* display, int width, int height) : display_(display) {
    window_ = vtkSmartPointer<vtkRenderWindow>::New();
    window_->SetDisplayId(display_);
    window_->SetOffScreenRendering(1);  // pictures only; nothing pops up on the screen
    window_->SetMultiSamples(0);
    window_->SetSize(width, height);
    window_->Start();  // makes the GLX context current, so that it can say what it is
    renderer_ = current_gl_renderer();
  }
  ~XContext() override {
    window_->Finalize();
    window_ = nullptr;
    XCloseDisplay(display_);
  }
  vtkRenderWindow* window() override { return window_; }
  std::string backend() const override { return "x"; }

 private:
  Display* display_;
  vtkSmartPointer<vtkRenderWindow> window_;
};

}  // namespace

std::unique_ptr<GlContext> make_x_context(int width, int height, std::string& why) {
  const char* display_name = std::getenv("DISPLAY");
  if (!display_name || !*display_name) {
    why = "DISPLAY is not set";
    return nullptr;
  }
  Display* display = XOpenDisplay(nullptr);
  if (!display) {
    why = std::string("cannot open X display '") + display_name + "'";
    return nullptr;
  }
  // VTK gives up hard when the server has no usable GLX: check that first.
  int glx_major = 0, glx_minor = 0, opcode = 0, event = 0, error = 0;
  if (!XQueryExtension(display, "GLX", &opcode, &event, &error) ||
      !glXQueryVersion(display, &glx_major, &glx_minor) || glx_major * 100 + glx_minor < 103) {
    XCloseDisplay(display);
    why = std::string("X display '") + display_name + "' has no GLX 1.3";
    return nullptr;
  }
  vtkNew<vtkRenderWindow> probe;  // the object factory must give an X window, not a generic one
  if (!probe->IsA("vtkXOpenGLRenderWindow")) {
    XCloseDisplay(display);
    why = std::string("VTK's render window is a ") + probe->GetClassName() + ", not an X window";
    return nullptr;
  }
  return std::make_unique<XContext>(display, width, height);
}

}  // namespace shaker::render
