// The glad loader fed by whichever back-end made the context current.
#include "steadyhand/render/gl_context.hpp"

#include <glad/gl.h>

#include <stdexcept>

namespace sh::render {

namespace {
GlGetProc g_get = nullptr;
GLADapiproc glad_get(const char* name) { return reinterpret_cast<GLADapiproc>(g_get(name)); }
}  // namespace

void load_gl(GlGetProc get) {
  g_get = get;
  const int version = gladLoadGL(glad_get);
  if (version == 0 || glGetString == nullptr || glGetString(GL_VERSION) == nullptr)
    throw std::runtime_error("could not load the OpenGL functions (no current context?)");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33)
    throw std::runtime_error("OpenGL 3.3 core is needed; the context offers " + gl_description());
}

std::string gl_description() {
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string("OpenGL ") + (v ? v : "?") + " (" + (r ? r : "?") + ")";
}

}  // namespace sh::render
