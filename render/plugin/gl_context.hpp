#pragma once
// A render window with a live OpenGL context behind it, from one of the run-time backends.
// Debian's VTK 9.1 knows only X, so every headless backend makes the context itself and hands
// it to a vtkGenericOpenGLRenderWindow.
#include <memory>
#include <string>

#include <vtkSmartPointer.h>

class vtkRenderWindow;

namespace shaker::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // The window to add renderers to; sized, ready to render, its context current.
  virtual vtkRenderWindow* window() = 0;
  // Which backend made it ("egl", "x", "osmesa").
  virtual std::string backend() const = 0;
  // The GL that draws, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  std::string renderer() const { return renderer_; }

 protected:
  std::string renderer_;
};

// GL_RENDERER and GL_VERSION of the current context.
std::string current_gl_renderer();

// Each backend: nullptr with the reason in `why` when it cannot run here.
std::unique_ptr<GlContext> make_egl_context(int width, int height, std::string& why);
std::unique_ptr<GlContext> make_x_context(int width, int height, std::string& why);
std::unique_ptr<GlContext> make_osmesa_context(int width, int height, std::string& why);

// The backend named by `gl` ("egl", "x", "osmesa", or "auto": egl, then x, then osmesa).
// Never aborts: nullptr and an `error` that names each backend tried and why it failed.
std::unique_ptr<GlContext> make_gl_context(const std::string& gl, int width, int height,
                                           std::string& error);

// How many GL contexts this process has made (a numeric run must show zero).
long gl_contexts_created();

}  // namespace shaker::render
