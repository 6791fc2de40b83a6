// `steadyhand bench-render`: frames per second of the renderer, off-screen with read-back and, with
// a display, in a window. A benchmark command, not a test: it reports medians and asserts nothing.
#include "steadyhand/app/commands.hpp"
#include "steadyhand/app/render/gl_context.hpp"
#include "steadyhand/app/render/render_frames.hpp"
#include "steadyhand/app/render/renderer.hpp"
#include "steadyhand/app/render/scene_from.hpp"
#include "steadyhand/app/render/window.hpp"
#include "steadyhand/app/snapshot.hpp"
#include "steadyhand/engine/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace sh {

namespace {

struct Figures {
  double median_ms = 0, p90_ms = 0;
  long triangles = 0;
};

/// Renders `frames` frames of a live session (16 ticks between frames, so the wire moves and the
/// mesh is rebuilt every frame); `present` reads back or swaps. Times each whole frame.
template <class Present>
Figures measure(render::Renderer& r, const SessionConfig& cfg, int w, int h, int frames, Present present) {
  Session s(cfg);
  PathFollower f(FollowerSettings{}, follower_seed(cfg.seed));
  TickInput in;
  auto step = [&](int n) {
    for (int i = 0; i < n; ++i) {
      in.pose = f.next(s.pathway(), 0.001);
      s.step(in);
    }
  };
  step(3000);
  std::vector<double> ms;
  for (int k = 0; k < frames + 5; ++k) {
    step(16);
    const auto t0 = std::chrono::steady_clock::now();
    render::Scene scene = render::scene_from(s, s.last(), {}, w, h);
    r.draw(scene);
    present();
    const double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (k >= 5) ms.push_back(dt);  // the first frames warm the caches and the shader JIT
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[ms.size() * 9 / 10], r.triangles_last_frame()};
}

void report(const char* what, int w, int h, int samples, const Figures& f) {
  std::printf("bench-render: %-30s %4dx%-4d msaa %d: median %6.2f ms (%6.1f fps), p90 %6.2f ms, %ld triangles\n", what,
              w, h, samples, f.median_ms, 1000.0 / f.median_ms, f.p90_ms, f.triangles);
}

}  // namespace

void add_bench_render_command(CLI::App& app, CommandList& out) {
  struct Opts {
    SessionOptions session;
    std::vector<std::string> sizes{"640x480", "1280x720"};
    int frames = 120;
    std::vector<int> samples{4, 1};
    bool window = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("bench-render",
                                   "Measure the renderer's frame rate: off-screen (OSMesa) with read-back, and with "
                                   "--window in an SDL window (e.g. under xvfb-run). Prints medians.");
  o->session.add_to(c);
  c->add_option("--sizes", o->sizes, "Frame sizes, WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--frames", o->frames, "Frames measured per configuration")->capture_default_str();
  c->add_option("--samples", o->samples, "MSAA sample counts to measure")->capture_default_str();
  c->add_flag("--window", o->window, "Also measure in a window (needs a display)");
  out.push_back({c, [o] {
                   if (o->frames < 1) throw InputError("--frames: must be >= 1");
                   const SessionConfig cfg = o->session.build();
                   std::vector<std::pair<int, int>> sizes;
                   for (const std::string& s : o->sizes) {
                     int w = 0, h = 0;
                     render::parse_size("--sizes", s, &w, &h);
                     sizes.emplace_back(w, h);
                   }
                   for (int samples : o->samples) {
                     if (samples < 1 || samples > 16) throw InputError("--samples: must be 1..16");
                     for (auto [w, h] : sizes) {
                       auto ctx = render::create_offscreen_context(w, h);
                       render::RendererOptions ro;
                       ro.samples = samples;
                       render::Renderer r(ro);
                       render::Image img;
                       const Figures f = measure(r, cfg, w, h, o->frames, [&] { r.read_pixels(w, h, img); });
                       report("off-screen + read-back", w, h, samples, f);
                       if (samples == o->samples.front() && w == sizes.back().first && h == sizes.back().second)
                         std::printf("bench-render: %s\n", ctx->description().c_str());
                     }
                   }
                   if (o->window) {
                     std::string why;
                     if (!render::display_available(&why)) {
                       std::printf("bench-render: window: no display (%s)\n", why.c_str());
                       return 0;
                     }
                     for (int samples : o->samples)
                       for (auto [w, h] : sizes) {
                         render::Window win("steadyhand bench-render", w, h);
                         render::RendererOptions ro;
                         ro.samples = samples;
                         render::Renderer r(ro);
                         int dw = w, dh = h;
                         win.drawable_size(&dw, &dh);
                         const Figures f = measure(r, cfg, dw, dh, o->frames, [&] { win.swap(); });
                         report("window (swap)", dw, dh, samples, f);
                         if (samples == o->samples.front() && w == sizes.back().first)
                           std::printf("bench-render: %s\n", win.description().c_str());
                       }
                   }
                   return 0;
                 }});
}

}  // namespace sh
