#pragma once
/// OpenGL contexts: the function-pointer loader every back-end feeds, and the off-screen context
/// interface (OSMesa now; an EGL surfaceless back-end can implement it when Mesa ≥ 25.1 drops
/// OSMesa).
#include <memory>
#include <string>

namespace sh::render {

using GlProc = void (*)();
/// Returns the address of a GL function by name (SDL_GL_GetProcAddress, OSMesaGetProcAddress…).
using GlGetProc = GlProc (*)(const char* name);

/// Loads every OpenGL 3.3 core function through `get` for the context current on this thread.
/// Throws std::runtime_error when the context is not 3.3 core capable.
void load_gl(GlGetProc get);

/// "OpenGL <version> (<renderer>)" of the current context.
std::string gl_description();

/// An off-screen OpenGL 3.3 core context with a default framebuffer of at least width × height.
class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  /// Makes the context current on this thread and (re)loads the GL functions.
  virtual void make_current() = 0;
  /// Grows or shrinks the default framebuffer (pixels); the context stays current.
  virtual void resize(int width, int height) = 0;
  virtual int width() const noexcept = 0;
  virtual int height() const noexcept = 0;
  /// e.g. "OSMesa: OpenGL 4.5 (llvmpipe …)".
  virtual std::string description() const = 0;
};

/// The off-screen back-end available here (OSMesa, loaded with dlopen at run time). Throws
/// std::runtime_error naming the missing library (Debian package libosmesa6) when there is none.
std::unique_ptr<OffscreenContext> create_offscreen_context(int width, int height);

}  // namespace sh::render
