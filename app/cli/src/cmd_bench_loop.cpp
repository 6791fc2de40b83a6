// `steadyhand bench-loop`: runs the 1 kHz haptic thread against a device for a while, optionally
// beside a busy load and/or the off-screen renderer, and prints its timing statistics.
#include "steadyhand/cli/cmd_bench_loop.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/busy_load.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/gl_context.hpp"
#include "steadyhand/render/render_frames.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/replays/header.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

namespace sh {

namespace {

/// The game loop's stand-in with --render: off-screen frames (OSMesa) of the haptic thread's latest
/// snapshot, read back like a screenshot, paced at a target rate. Measures what it achieved.
struct RenderLoad {
  int width = 0, height = 0;
  std::unique_ptr<render::OffscreenContext> ctx;
  std::unique_ptr<render::Renderer> renderer;
  render::Image image;
  std::vector<double> frame_ms;  ///< scene + draw + read-back of each frame
  std::uint64_t frames = 0;

  RenderLoad(int w, int h) : width(w), height(h) {
    ctx = render::create_offscreen_context(w, h);
    render::RendererOptions ro;
    ro.samples = 1;  // what `play` uses on llvmpipe
    renderer = std::make_unique<render::Renderer>(ro);
    frame_ms.reserve(1 << 16);
  }
  void frame(const HapticSnapshot& snap, const SessionConfig& cfg, double haptic_rate_hz) {
    const auto t0 = std::chrono::steady_clock::now();
    render::HudContext hud;
    hud.haptic_rate_hz = haptic_rate_hz;
    renderer->draw(render::scene_from(snap, cfg, hud, width, height));
    renderer->read_pixels(width, height, image);
    frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++frames;
  }
};

void print_hist(const char* label, const TimingHistogram& h) {
  std::printf("bench-loop: %-9s median %8.1f us  p99 %8.1f us  max %8.1f us  (min %.1f us, %llu samples)\n", label,
              h.quantile_ns(0.5) / 1e3, h.quantile_ns(0.99) / 1e3, static_cast<double>(h.max_ns()) / 1e3,
              static_cast<double>(h.min_ns()) / 1e3, static_cast<unsigned long long>(h.count()));
}

// The load starts first: only the haptic thread is switched to FIFO, and nothing inherits it.
// Waits (up to 5 s) until every load thread has made a pass over its buffer.
std::unique_ptr<BusyLoad> start_load(const BenchLoopArgs& a) {
  if (!a.load) return nullptr;
  auto load = std::make_unique<BusyLoad>(a.load_threads > 0 ? a.load_threads : default_load_threads());
  const auto t0 = std::chrono::steady_clock::now();
  while (load->passes() < static_cast<std::uint64_t>(load->threads()) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return load;
}

HapticSettings haptic_settings(const BenchLoopArgs& a) {
  HapticSettings hs;
  hs.spin_ns = std::llround(a.spin_us * 1e3);
  hs.fifo = !a.no_fifo;
  hs.fifo_priority = a.priority;
  hs.lock_memory = !a.no_mlock;
  hs.cpu = a.cpu;
  return hs;
}

// Stands in for the game loop: reads the snapshot at ~60 Hz (--render-fps) while the haptic thread
// runs, and with --render draws it. Frames are paced on absolute deadlines; a late frame starts
// at once (no catching up by bursts). Returns the snapshots read.
std::uint64_t read_snapshots(const BenchLoopArgs& a, HapticThread& haptic, RenderLoad* renderer,
                             const SessionConfig& cfg) {
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(a.seconds);
  const auto frame_period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / (renderer ? a.render_fps : 60.0)));
  auto next = start;
  std::uint64_t frames = 0, last_tick = 0, first_tick = 0;
  auto first_tick_time = start;
  while (std::chrono::steady_clock::now() < end && haptic.running()) {
    next += frame_period;
    const auto now = std::chrono::steady_clock::now();
    if (next > now)
      std::this_thread::sleep_until(next);
    else
      next = now;
    const HapticSnapshot& s = haptic.snapshot();
    if (s.valid && s.tick >= last_tick) last_tick = s.tick;
    if (s.valid && first_tick == 0) {
      first_tick = s.tick;
      first_tick_time = std::chrono::steady_clock::now();
    }
    if (renderer && s.valid) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - first_tick_time).count();
      renderer->frame(s, cfg, elapsed > 0.5 ? double(s.tick - first_tick) / elapsed : std::nan(""));
    }
    ++frames;
  }
  return frames;
}

void print_renderer(const BenchLoopArgs& a, const RenderLoad& renderer, double wall_s) {
  std::vector<double> ms = renderer.frame_ms;
  std::sort(ms.begin(), ms.end());
  const auto q = [&](double p) {
    return ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, std::size_t(p * double(ms.size())))];
  };
  std::printf(
      "bench-loop: renderer  %llu frames %dx%d in %.2f s: %.1f fps achieved (target %s); frame median %.2f ms, "
      "p99 %.2f ms\n",
      static_cast<unsigned long long>(renderer.frames), renderer.width, renderer.height, wall_s,
      double(renderer.frames) / wall_s, format_double(a.render_fps).c_str(), q(0.5), q(0.99));
}

// The haptic thread's timing statistics and whether they meet the targets.
void print_timing(HapticThread& haptic) {
  const LoopTiming& t = haptic.timing();
  const LoopCounters& c = t.counters;
  const double period_us = static_cast<double>(haptic.period_ns()) / 1e3;
  print_hist("period", t.period);
  std::printf("bench-loop: %-9s p1 %8.1f us  p99 %8.1f us  (target within +-100 us of %.0f us)\n", "period",
              t.period.quantile_ns(0.01) / 1e3, t.period.quantile_ns(0.99) / 1e3, period_us);
  print_hist("|jitter|", t.jitter);
  print_hist("lateness", t.lateness);
  print_hist("compute", t.compute);
  const WatchdogStatus& wd = haptic.snapshot().watchdog;  // the last tick's snapshot
  std::printf("bench-loop: missed deadlines %llu (%.4f %%), overruns %llu, wrench zeroed on %llu ticks\n",
              static_cast<unsigned long long>(c.missed_deadlines), t.missed_percent(),
              static_cast<unsigned long long>(c.overruns), static_cast<unsigned long long>(wd.zeroed_ticks));
  if (wd.message[0]) std::printf("bench-loop: last fault: %s\n", wd.message);
  const bool period_ok = std::fabs(t.period.quantile_ns(0.99) / 1e3 - period_us) <= 100.0 &&
                         std::fabs(t.period.quantile_ns(0.01) / 1e3 - period_us) <= 100.0;
  const bool missed_ok = t.missed_percent() < 0.1;
  std::printf("bench-loop: targets: period p1/p99 within +-100 us: %s; missed deadlines < 0.1 %%: %s\n",
              period_ok ? "met" : "NOT met", missed_ok ? "met" : "NOT met");
}

}  // namespace

void BenchLoopArgs::add_options(CLI::App& c) {
  add_session_options(c, session);
  c.add_option("--seconds,-n", seconds, "How long to run, s")
      ->capture_default_str()
      ->check(real_range(0.0, 3600.0, true, false, "s"));
  c.add_option("--device,-D", device, "Device: " + device_names())->capture_default_str();
  c.add_flag("--load", load,
             "Run busy threads beside it: a floating-point chain plus a 32 MB memory sweep each, without sleeping");
  c.add_option("--load-threads", load_threads, "Busy threads with --load (default: hardware threads - 1, at least 1)")
      ->check(int_range(0));
  c.add_option("--spin-us", spin_us,
               "Busy-wait before each deadline, us (absorbs the wake-up latency; costs that share of a core)")
      ->capture_default_str()
      ->check(real_range(0.0, 1000.0, false, true, "us"));
  c.add_option("--priority", priority, "SCHED_FIFO priority 1..99")->capture_default_str()->check(int_range(1, 99));
  c.add_flag("--no-fifo", no_fifo, "Do not ask for SCHED_FIFO");
  c.add_flag("--no-mlock", no_mlock, "Do not lock memory (mlockall)");
  c.add_option("--w5d-address", w5d_address, "--device w5d: address a.b.c.d[:port] (default: discover by broadcast)");
  c.add_option("--participant", participant, "--device scripted: participant index in the default population")
      ->capture_default_str();
  c.add_option("--render", render,
               "Also render off-screen frames (OSMesa) of the haptic thread's snapshot on the main thread, "
               "WIDTHxHEIGHT, read back every frame");
  c.add_option("--render-fps", render_fps, "--render: frames per second to aim for")
      ->capture_default_str()
      ->check(real_range(0.0, 1000.0, true, false, ""));
  c.add_option("--cpu", cpu, "Pin the haptic thread to this CPU (default: not pinned)");
}

int run(const BenchLoopArgs& a) {
  int render_w = 0, render_h = 0;
  if (!a.render.empty()) render::parse_size("--render", a.render, &render_w, &render_h);
  const DeviceEntry& entry = find_device(a.device);

  SessionConfig cfg = a.session.build();
  cfg.input = entry.input;
  // No completion or time-out during a benchmark longer than the rules allow.
  cfg.rules.timeout_s = std::max(cfg.rules.timeout_s, a.seconds + 10.0);
  auto session = std::make_unique<Session>(cfg);
  // The game's recorded run hashes the state at the recording's keyframes only: so does this one.
  session->set_hash_interval(ReplayHeader{}.keyframe_interval);
  DeviceOptions dopt;
  dopt.session = session.get();
  dopt.seed = cfg.seed;
  dopt.participant = a.participant;
  dopt.w5d.address = a.w5d_address;
  std::unique_ptr<Device> device = make_device(a.device, dopt);
  std::unique_ptr<BusyLoad> load = start_load(a);
  // The renderer (context, shaders, fonts) is ready before the haptic thread starts.
  std::unique_ptr<RenderLoad> renderer;
  if (render_w > 0) renderer = std::make_unique<RenderLoad>(render_w, render_h);
  HapticThread haptic(std::move(session), *device, haptic_settings(a));

  std::printf(
      "bench-loop: device %s, %s, %s s, %s\n", entry.name, std::string(method_name(cfg.method)).c_str(),
      format_double(a.seconds).c_str(),
      load ? ("load: " + std::to_string(load->threads()) + " busy thread(s) (FP chain + 32 MB memory sweep)").c_str()
           : "no load");
  const RealtimeStatus rt = haptic.start();
  std::printf("bench-loop: scheduling: %s\n", rt.describe().c_str());
  if (renderer)
    std::printf(
        "bench-loop: rendering %dx%d off-screen frames with read-back at up to %s fps on the main thread (%s)\n",
        render_w, render_h, format_double(a.render_fps).c_str(), renderer->ctx->description().c_str());
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t frames = read_snapshots(a, haptic, renderer.get(), cfg);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  haptic.stop();
  if (load) load->stop();

  const LoopCounters& c = haptic.timing().counters;
  std::printf(
      "bench-loop: %llu ticks (%.3f s simulated), %llu deadlines skipped (not simulated), %llu snapshots read\n",
      static_cast<unsigned long long>(c.ticks), static_cast<double>(c.ticks) * cfg.params.dt,
      static_cast<unsigned long long>(c.skipped_deadlines), static_cast<unsigned long long>(frames));
  if (renderer) print_renderer(a, *renderer, wall_s);
  print_timing(haptic);
  return 0;
}

}  // namespace sh
