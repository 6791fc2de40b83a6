// The windowed game loop: events → game flow → session steps → scene → renderer → swap.
//
// For now the session is stepped on the main thread in real time (the wall-clock milliseconds
// since the last frame, at most 100 a frame), with the path follower as the input; the haptic
// thread and the devices replace both when they are integrated: the loop then reads the session's
// latest output from the haptic thread instead of stepping it.
#include "steadyhand/app/assets.hpp"
#include "steadyhand/app/game_flow.hpp"
#include "steadyhand/app/input_map.hpp"
#include "steadyhand/app/play.hpp"
#include "steadyhand/app/render/renderer.hpp"
#include "steadyhand/app/render/scene_from.hpp"
#include "steadyhand/app/render/window.hpp"
#include "steadyhand/app/snapshot.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

#include <SDL.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

namespace sh {

namespace {

using Clock = std::chrono::steady_clock;

std::string fmt(const char* f, double v) {
  char b[96];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// The session and its scripted input for one run.
struct Run {
  std::unique_ptr<Session> session;
  std::unique_ptr<PathFollower> follower;
  double tick_budget = 0.0;  // real-time ticks owed, fractional
};

}  // namespace

int play_window(const PlayOptions& opt) {
  render::Window win("steadyhand", opt.width, opt.height);
  render::RendererOptions ro;
  // Auto (0): 4× MSAA on a GPU; none on Mesa's software rasterisers, where 4× MSAA costs about 2.5×
  // the frame time (bench-render) and the display rate matters more.
  const std::string gl = win.description();
  const bool software = gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
  ro.samples = opt.samples > 0 ? opt.samples : (software ? 1 : 4);
  render::Renderer renderer(ro);
  std::printf("play: %s\n", win.description().c_str());

  // The menu cycles the built-in pathways; a pathway file given with --pathway is entry 1's
  // replacement only when it is not a number.
  GameSelection initial;
  initial.method = method_option(opt.session.method);
  try {
    initial.pathway = std::stoi(opt.session.pathway);
  } catch (...) {
    initial.pathway = 1;
  }
  const bool custom_pathway = opt.session.pathway != std::to_string(initial.pathway);
  GameFlowSettings fs;
  fs.countdown_s = opt.countdown_s;
  fs.pathway_count = kBuiltinPathwayCount;
  fs.seed = opt.session.seed;
  GameFlow flow(fs, initial);

  Run run;
  int built_pathway = -1;
  Method built_method = initial.method;
  auto build = [&](Method m) {
    SessionOptions so = opt.session;
    if (!(custom_pathway && flow.selection().pathway == initial.pathway))
      so.pathway = std::to_string(flow.selection().pathway);
    so.method = std::string(method_name(m));
    run.session = std::make_unique<Session>(so.build());
    run.follower = std::make_unique<PathFollower>(opt.follower, follower_seed(opt.session.seed + static_cast<std::uint64_t>(flow.runs())));
    run.tick_budget = 0.0;
    built_pathway = flow.selection().pathway;
    built_method = m;
  };
  build(initial.method);

  bool stepping = false;
  Command pending;  // applied with the next tick
  auto apply = [&](Effect e) {
    switch (e) {
      case Effect::NewSession: build(flow.run_method()); stepping = false; break;
      case Effect::BeginRun: stepping = true; break;
      case Effect::Pause: pending.kind = CommandKind::Pause; break;
      case Effect::Resume: pending.kind = CommandKind::Resume; break;
      case Effect::EndRun: stepping = false; break;
      case Effect::Quit:
      case Effect::None: break;
    }
  };
  if (opt.autostart) apply(flow.handle(Action::Start));

  const auto t0 = Clock::now();
  auto last = t0;
  long frames = 0;
  // The step rate over the last ~0.5 s, shown as the HUD's haptic rate.
  auto rate_t = t0;
  std::uint64_t rate_ticks = 0;
  double rate_hz = std::numeric_limits<double>::quiet_NaN();
  render::Image shot;
  bool quit = false;
  while (!quit) {
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
      if (ev.type == SDL_QUIT) quit = true;
      if (ev.type == SDL_KEYDOWN && !ev.key.repeat) apply(flow.handle(action_for_key(ev.key.keysym.sym)));
    }
    if (flow.state() == GameState::Quit) quit = true;
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const bool fixed = opt.ticks_per_frame > 0;
    apply(flow.advance(fixed ? opt.ticks_per_frame * 0.001 : dt));

    // The menu previews the selected pathway.
    if (flow.state() == GameState::Menu &&
        (built_pathway != flow.selection().pathway || built_method != flow.selection().method))
      build(flow.selection().method);

    if (stepping && run.session) {
      int n = 0;
      if (fixed) {
        n = opt.ticks_per_frame;
      } else {
        run.tick_budget = std::min(run.tick_budget + dt * 1000.0, 100.0);
        n = static_cast<int>(run.tick_budget);
        run.tick_budget -= n;
      }
      Session& s = *run.session;
      TickInput in;
      for (int i = 0; i < n && !s.finished(); ++i) {
        in.pose = run.follower->next(s.pathway(), s.model().params.dt);
        in.command = pending;
        pending = {};
        s.step(in);
        ++rate_ticks;
      }
      if (s.finished()) apply(flow.session_finished());
    }
    if (const double span = std::chrono::duration<double>(now - rate_t).count(); span >= 0.5) {
      rate_hz = fixed ? std::numeric_limits<double>::quiet_NaN() : double(rate_ticks) / span;
      rate_t = now;
      rate_ticks = 0;
    }

    int w = 0, h = 0;
    win.drawable_size(&w, &h);
    render::HudContext hc;
    hc.haptic_rate_hz = stepping ? rate_hz : std::numeric_limits<double>::quiet_NaN();
    hc.blind = flow.selection().blind && flow.state() != GameState::Menu;
    if (flow.paused()) hc.status = "PAUSED";
    else if (flow.state() == GameState::Menu) hc.status = "MENU";
    else if (flow.state() == GameState::Countdown) hc.status = "GET READY";
    render::Scene scene = render::scene_from(*run.session, run.session->last(), hc, w, h);
    if (flow.state() == GameState::Menu) {
      scene.overlay_title = "steadyhand";
      const std::string path_name = run.session->config().pathway.name;
      scene.overlay = {
          "pathway   <  " + std::to_string(flow.selection().pathway) + ": " + path_name + "  >   (Left/Right)",
          std::string("method    <  ") + (flow.selection().blind ? "blind" : std::string(method_name(flow.selection().method))) +
              "  >   (Up/Down, B: blind)",
          "",
          "Enter: start      H: help      Esc: quit"};
    } else if (flow.state() == GameState::Countdown) {
      scene.banner = std::to_string(static_cast<int>(std::ceil(std::max(flow.countdown_left(), 0.001))));
    } else if (flow.state() == GameState::Results) {
      const Metrics& m = run.session->metrics();
      const bool done = run.session->phase() == Phase::Completed;
      scene.overlay_title = done ? "Completed in " + fmt("%.2f s", m.completion_s) : "Timed out";
      scene.overlay = {"method            " + std::string(method_name(flow.run_method())),
                       "mean separation   " + fmt("%.2f mm", m.mean_separation_mm()),
                       "contact           " + fmt("%.1f %%", m.contact_percent()),
                       "mean power        " + fmt("%.3f mW", m.mean_power_mW()),
                       "energy absorbed   " + fmt("%.2f mJ", m.energy_absorbed_mJ),
                       "peak force        " + fmt("%.2f N", m.peak_force_N),
                       "",
                       "R: again      M: menu      Esc: quit"};
    }
    if (flow.help_visible()) {
      scene.overlay_title = "Keys";
      scene.overlay = help_lines();
      scene.banner.clear();
    }
    renderer.draw(scene);
    ++frames;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if ((opt.seconds > 0 && elapsed >= opt.seconds) || (opt.frames > 0 && frames >= opt.frames)) quit = true;
    if (quit && !opt.screenshot.empty()) {
      // The back buffer, before the swap: what the player would have seen next.
      renderer.read_pixels(w, h, shot);
      render::write_png(opt.screenshot, shot);
    }
    win.swap();
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("play: %ld frames in %.2f s (%.1f fps), state %s\n", frames, elapsed, double(frames) / elapsed,
              game_state_name(flow.state()));
  if (!opt.screenshot.empty()) std::printf("play: screenshot %s\n", opt.screenshot.c_str());
  return 0;
}

}  // namespace sh
