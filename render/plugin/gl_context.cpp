// Picks a GL backend at run time. Every failure is collected, never fatal.
#include <atomic>
#include <vector>

#include "gl_context.hpp"

#include <GL/gl.h>

namespace shaker::render {
namespace {
std::atomic<long> contexts_created{0};
}

std::string current_gl_renderer() {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "unknown renderer") + ", OpenGL " + (version ? version : "?");
}

long gl_contexts_created() { return contexts_created.load(); }

std::unique_ptr<GlContext> make_gl_context(const std::string& gl, int width, int height,
                                           std::string& error) {
  std::vector<std::string> order;
  if (gl == "auto") {
    order = {"egl", "x", "osmesa"};
  } else if (gl == "egl" || gl == "x" || gl == "osmesa") {
    order = {gl};
  } else {
    error = "unknown GL backend '" + gl + "' (choose egl, x, osmesa or auto)";
    return nullptr;
  }
  std::string failures;
  for (const std::string& name : order) {
    std::string why;
    std::unique_ptr<GlContext> context;
    if (name == "egl") context = make_egl_context(width, height, why);
    if (name == "x") context = make_x_context(width, height, why);
    if (name == "osmesa") context = make_osmesa_context(width, height, why);
    if (context) {
      ++contexts_created;
      return context;
    }
    failures += (failures.empty() ? "" : "; ") + name + ": " + why;
  }
  error = "no usable GL backend (" + failures + ")";
  return nullptr;
}

}  // namespace shaker::render
