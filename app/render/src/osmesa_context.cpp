// The OSMesa back-end of OffscreenContext.
//
// libOSMesa is loaded with dlopen(RTLD_LOCAL) at run time rather than linked: it exports the gl*
// symbols too, and a binary linking both it and libGL was seen to bind direct GL calls to a no-op
// dispatch. Loaded locally, nothing of it enters the global symbol namespace; every GL function is
// fetched through OSMesaGetProcAddress into glad's pointers. The window path never loads it (SDL
// dlopens libGL for the window), so a process has only the GL it asked for.
//
// OSMesa was removed from Mesa 25.1; an EGL surfaceless context (EGL_MESA_platform_surfaceless)
// is the replacement back-end to add beside this one in create_offscreen_context().
#include "steadyhand/base/errors.hpp"
#include "steadyhand/render/gl_context.hpp"

#include <dlfcn.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sh::render {

namespace {

// From <GL/osmesa.h>, which is not included: it pulls in <GL/gl.h>, whose prototypes clash with
// glad's.
using OSMesaContext = struct osmesa_context*;
constexpr int kOsmesaDepthBits = 0x30, kOsmesaStencilBits = 0x31, kOsmesaProfile = 0x33, kOsmesaCoreProfile = 0x34,
              kOsmesaMajor = 0x36, kOsmesaMinor = 0x37, kOsmesaFormat = 0x22, kOsmesaRgba = 0x1908 /* GL_RGBA */;
constexpr unsigned kGlUnsignedByte = 0x1401;

struct OsMesaApi {
  OSMesaContext (*create_attribs)(const int*, OSMesaContext) = nullptr;
  unsigned char (*make_current)(OSMesaContext, void*, unsigned, int, int) = nullptr;
  void (*destroy)(OSMesaContext) = nullptr;
  GlProc (*get_proc)(const char*) = nullptr;
};

// Loaded once, never unloaded (Mesa does not support being unloaded).
const OsMesaApi& osmesa() {
  static const OsMesaApi api = [] {
    void* h = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"})
      if ((h = dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    if (!h)
      throw std::runtime_error("off-screen rendering needs libOSMesa (Debian package libosmesa6): " +
                               std::string(dlerror()));
    OsMesaApi a;
    a.create_attribs = reinterpret_cast<decltype(a.create_attribs)>(dlsym(h, "OSMesaCreateContextAttribs"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(dlsym(h, "OSMesaMakeCurrent"));
    a.destroy = reinterpret_cast<decltype(a.destroy)>(dlsym(h, "OSMesaDestroyContext"));
    a.get_proc = reinterpret_cast<decltype(a.get_proc)>(dlsym(h, "OSMesaGetProcAddress"));
    if (!a.create_attribs || !a.make_current || !a.destroy || !a.get_proc)
      throw std::runtime_error("libOSMesa lacks OSMesaCreateContextAttribs (Mesa >= 11.2 needed)");
    return a;
  }();
  return api;
}

GlProc osmesa_get_proc(const char* name) { return osmesa().get_proc(name); }

class OsMesaContext final : public OffscreenContext {
 public:
  OsMesaContext(int w, int h) {
    const int attribs[] = {kOsmesaFormat,
                           kOsmesaRgba,
                           kOsmesaDepthBits,
                           24,
                           kOsmesaStencilBits,
                           8,
                           kOsmesaProfile,
                           kOsmesaCoreProfile,
                           kOsmesaMajor,
                           3,
                           kOsmesaMinor,
                           3,
                           0};
    ctx_ = osmesa().create_attribs(attribs, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core context");
    resize(w, h);
  }
  ~OsMesaContext() override { osmesa().destroy(ctx_); }

  void make_current() override {
    if (!osmesa().make_current(ctx_, buffer_.data(), kGlUnsignedByte, w_, h_))
      throw std::runtime_error("OSMesaMakeCurrent failed");
    load_gl(&osmesa_get_proc);
  }
  void resize(int w, int h) override {
    // The sizes are checked where they are given (--size: 16..8192).
    SH_DEMAND(w >= 1 && h >= 1 && w <= 16384 && h <= 16384,
              "off-screen size " + std::to_string(w) + "x" + std::to_string(h) + " out of range");
    w_ = w;
    h_ = h;
    buffer_.assign(static_cast<std::size_t>(w) * h, 0);
    make_current();
  }
  int width() const noexcept override { return w_; }
  int height() const noexcept override { return h_; }
  std::string description() const override { return "OSMesa: " + gl_description(); }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint32_t> buffer_;  // the default framebuffer, RGBA8
  int w_ = 0, h_ = 0;
};

}  // namespace

std::unique_ptr<OffscreenContext> create_offscreen_context(int width, int height) {
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace sh::render
