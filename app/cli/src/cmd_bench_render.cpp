// `steadyhand bench-render`: frames per second of the renderer, off-screen with read-back and, with
// a display, in a window. A benchmark command, not a test: it reports medians and asserts nothing.
#include "steadyhand/cli/cmd_bench_render.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/game/snapshot.hpp"
#include "steadyhand/render/gl_context.hpp"
#include "steadyhand/render/render_frames.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/render/window.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

namespace sh {

namespace {

struct Figures {
  double median_ms = 0, p90_ms = 0;
  double cpu_ms = 0;   ///< median CPU time of the whole process (every llvmpipe thread) a frame
  double draw_ms = 0;  ///< median of draw() up to glFinish (the GPU, or llvmpipe, done)
  long triangles = 0;
};

double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) / 1e6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Renders `frames` frames of a live session (16 ticks between frames, so the wire moves and the
/// mesh is rebuilt every frame); `present` reads back or swaps. Times each whole frame.
/// With finish_between, glFinish after draw() splits the frame into drawing and presenting
/// (read-back or swap); it serialises the two, so the total is then a little higher.
template <class Present>
Figures measure(render::Renderer& r, const SessionConfig& cfg, int w, int h, int frames, bool finish_between,
                Present present) {
  Session s(cfg);
  RunLoop loop(s);
  FollowerInput input(FollowerSettings{}, cfg.seed);
  // Past the run's end too: the wire goes on moving.
  auto step = [&](int n) {
    loop.run(input, {.max_ticks = s.ticks() + static_cast<std::uint64_t>(n), .at_finish = false});
  };
  step(3000);
  std::vector<double> ms, cpu, draw;
  for (int k = 0; k < frames + 5; ++k) {
    step(16);
    const double c0 = process_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    render::Scene scene = render::scene_from(s, s.last(), {}, w, h);
    r.draw(scene);
    if (finish_between) r.finish();
    const auto t1 = std::chrono::steady_clock::now();
    present();
    const auto t2 = std::chrono::steady_clock::now();
    const double c1 = process_cpu_ms();
    if (k < 5) continue;  // the first frames warm the caches and the shader JIT
    ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
    draw.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    cpu.push_back(c1 - c0);
  }
  Figures fig;
  fig.triangles = r.triangles_last_frame();
  fig.cpu_ms = median(cpu);
  fig.draw_ms = finish_between ? median(draw) : 0.0;
  std::sort(ms.begin(), ms.end());
  fig.median_ms = ms[ms.size() / 2];
  fig.p90_ms = ms[ms.size() * 9 / 10];
  return fig;
}

void report(const char* what, int w, int h, int samples, const Figures& f) {
  std::printf(
      "bench-render: %-30s %4dx%-4d msaa %d: median %6.2f ms (%6.1f fps), p90 %6.2f ms, CPU %6.2f ms/frame, %ld "
      "triangles\n",
      what, w, h, samples, f.median_ms, 1000.0 / f.median_ms, f.p90_ms, f.cpu_ms, f.triangles);
  if (f.draw_ms > 0)
    std::printf("bench-render: %-30s   of which draw to glFinish %6.2f ms, present %6.2f ms\n", "", f.draw_ms,
                f.median_ms - f.draw_ms);
}

}  // namespace

void BenchRenderArgs::add_options(CLI::App& c) {
  add_session_options(c, session);
  c.add_option("--sizes", sizes, "Frame sizes, WIDTHxHEIGHT")->capture_default_str();
  c.add_option("--frames", frames, "Frames measured per configuration")->capture_default_str()->check(int_range(1));
  c.add_option("--samples", samples, "MSAA sample counts to measure")->capture_default_str()->check(int_range(1, 16));
  c.add_flag("--window", window, "Also measure in a window (needs a display)");
  c.add_flag("--phases", phases, "glFinish after drawing: report drawing and presenting apart");
}

namespace {

void measure_offscreen(const BenchRenderArgs& a, const SessionConfig& cfg,
                       const std::vector<std::pair<int, int>>& sizes) {
  for (int samples : a.samples) {
    for (auto [w, h] : sizes) {
      auto ctx = render::create_offscreen_context(w, h);
      render::RendererOptions ro;
      ro.samples = samples;
      render::Renderer r(ro);
      render::Image img;
      const Figures f = measure(r, cfg, w, h, a.frames, a.phases, [&] { r.read_pixels(w, h, img); });
      report("off-screen + read-back", w, h, samples, f);
      if (samples == a.samples.front() && w == sizes.back().first && h == sizes.back().second)
        std::printf("bench-render: %s\n", ctx->description().c_str());
    }
  }
}

void measure_window(const BenchRenderArgs& a, const SessionConfig& cfg, const std::vector<std::pair<int, int>>& sizes) {
  std::string why;
  if (!render::display_available(&why)) {
    std::printf("bench-render: window: no display (%s)\n", why.c_str());
    return;
  }
  for (int samples : a.samples)
    for (auto [w, h] : sizes) {
      render::Window win("steadyhand bench-render", w, h);
      render::RendererOptions ro;
      ro.samples = samples;
      render::Renderer r(ro);
      int dw = w, dh = h;
      win.drawable_size(&dw, &dh);
      const Figures f = measure(r, cfg, dw, dh, a.frames, a.phases, [&] { win.swap(); });
      report("window (swap)", dw, dh, samples, f);
      if (samples == a.samples.front() && w == sizes.back().first)
        std::printf("bench-render: %s\n", win.description().c_str());
    }
}

}  // namespace

int run(const BenchRenderArgs& a) {
  const SessionConfig cfg = a.session.build();
  std::vector<std::pair<int, int>> sizes;
  for (const std::string& s : a.sizes) {
    int w = 0, h = 0;
    render::parse_size("--sizes", s, &w, &h);
    sizes.emplace_back(w, h);
  }
  measure_offscreen(a, cfg, sizes);
  if (a.window) measure_window(a, cfg, sizes);
  return 0;
}

}  // namespace sh
