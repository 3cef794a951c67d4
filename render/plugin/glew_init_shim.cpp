// VTK 9.1 calls glewInit() and treats any error as fatal. Debian's GLEW is built for GLX only:
// under an EGL context it loads every GL entry point and then fails in glxewInit() with
// GLEW_ERROR_NO_GLX_DISPLAY, because there is no GLX display. That code is harmless here, so
// this definition, found before libGLEW's in the module's symbol scope, maps it to GLEW_OK and
// forwards everything else from the real glewInit.
#include <dlfcn.h>

#include <GL/glew.h>

extern "C" __attribute__((visibility("default"))) GLenum GLEWAPIENTRY glewInit(void) {
  using GlewInit = GLenum (*)();
  static const auto real_glew_init = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real_glew_init) return GLEW_ERROR_NO_GL_VERSION;
  const GLenum status = real_glew_init();
  return status == GLEW_ERROR_NO_GLX_DISPLAY ? GLEW_OK : status;
}
