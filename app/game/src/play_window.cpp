// The windowed game loop: events → game flow → device → haptic thread → snapshot → scene →
// renderer → swap.
//
// Each run builds its session, its device (make_device: any device of the device layer) and a
// HapticThread that owns the session and steps it at 1 kHz against the device; the main loop
// only feeds the interactive devices (mouse, gamepad, 3-D mouse) from SDL events, reads the
// thread's latest snapshot to draw it, posts pause/resume as haptic commands, and drains the
// thread's tick records into the run's recording.
//
// With --ticks-per-frame N > 0 there is no haptic thread: the main thread steps the session N
// ticks a frame and exchanges with the device itself, so frames are reproducible (tests).
#include "steadyhand/game/buzzer.hpp"
#include "steadyhand/game/game_flow.hpp"
#include "steadyhand/game/input_map.hpp"
#include "steadyhand/game/play.hpp"
#include "steadyhand/game/play_recording.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/window.hpp"
#include "steadyhand/game/snapshot.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"
#include "steadyhand/devices/interactive_device.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

#include <SDL.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>

namespace sh {

namespace {

using Clock = std::chrono::steady_clock;

/// The camera's frame as the interactive devices map screen directions through it.
ViewFrame view_of(const render::Camera& c) {
  ViewFrame v;
  v.forward = (c.centre - c.eye).normalized();
  v.right = v.forward.cross(c.up).normalized();
  v.up = v.right.cross(v.forward);
  return v;
}

/// One run. The members are declared so that destruction stops the haptic thread first, before
/// the recorder, the sink and the device it uses go.
struct Run {
  SessionConfig cfg;
  std::string device_name;
  std::string method_label;               // the method's name, or "blind"
  std::unique_ptr<Session> session;       // ours until the haptic thread takes it at BeginRun
  std::unique_ptr<Device> device;
  InteractiveDevice* interactive = nullptr;
  DeviceCapabilities caps;
  Wrench wrench;                          // stepped mode: the previous tick's saturated wrench
  std::unique_ptr<RecordQueueSink> sink;
  std::unique_ptr<PlayRecorder> recorder;
  std::unique_ptr<HapticThread> haptic;

  bool threaded() const noexcept { return haptic && haptic->running(); }
  /// The session while no thread steps it.
  const Session& session_view() const { return haptic ? haptic->session() : *session; }
};

}  // namespace

std::vector<std::pair<std::string, double>> play_device_settings(const PlayOptions& opt, const std::string& device,
                                                                  std::uint64_t device_seed) {
  const GameSettings& g = opt.settings;
  std::vector<std::pair<std::string, double>> s = {{"device_seed", static_cast<double>(device_seed)}};
  if (device == "scripted") s.emplace_back("participant", g.participant);
  if (device == "mouse")
    s.insert(s.end(), {{"mm_per_px", g.mouse.mm_per_px}, {"wheel_mm", g.mouse.wheel_mm},
                       {"rad_per_px", g.mouse.rad_per_px}, {"nudge_mm", g.mouse.nudge_mm},
                       {"depth_step_mm", g.mouse.depth_step_mm}});
  if (device == "gamepad")
    s.insert(s.end(), {{"dead_zone", g.gamepad.dead_zone}, {"exponent", g.gamepad.exponent},
                       {"max_speed_mm_s", g.gamepad.max_speed_mm_s},
                       {"max_depth_speed_mm_s", g.gamepad.max_depth_speed_mm_s},
                       {"max_tilt_rate_rad_s", g.gamepad.max_tilt_rate_rad_s}});
  if (device == "follower" || device == "handle-follower")
    s.insert(s.end(), {{"speed_mm_s", opt.follower.speed_mm_s}, {"lateral_offset_mm", opt.follower.lateral_offset_mm},
                       {"wobble_mm", opt.follower.wobble_mm}, {"tilt_rad", opt.follower.tilt_rad}});
  return s;
}

int play_window(const PlayOptions& opt) {
  const GameSettings& g = opt.settings;
  render::Window win("steadyhand", g.width, g.height);
  // The sound, after the window so it closes first. No audio device is not an error: say why.
  BuzzerSettings bs;
  bs.enabled = g.audio_enabled;
  bs.volume = g.audio_volume;
  const std::unique_ptr<Buzzer> buzzer = Buzzer::open(bs);
  if (buzzer->available())
    std::printf("play: sound: %s\n", buzzer->driver().c_str());
  else if (g.audio_enabled)
    std::printf("play: no sound: %s\n", buzzer->why().c_str());
  render::RendererOptions ro;
  // Auto (0): 4× MSAA on a GPU; none on Mesa's software rasterisers, where 4× MSAA costs about 2.5×
  // the frame time (bench-render) and the display rate matters more.
  const std::string gl = win.description();
  const bool software = gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
  ro.samples = g.samples > 0 ? g.samples : (software ? 1 : 4);
  render::Renderer renderer(ro);
  std::printf("play: %s\n", win.description().c_str());

  // The menu cycles the built-in pathways; a pathway file given with --pathway is entry 1's
  // replacement only when it is not a number. The devices are the registry's, in its order.
  const auto registry = device_registry();
  GameSelection initial;
  initial.method = method_option(opt.session.method);
  initial.blind = g.blind;
  try {
    initial.pathway = std::stoi(opt.session.pathway);
  } catch (...) {
    initial.pathway = 1;
  }
  for (std::size_t i = 0; i < registry.size(); ++i)
    if (g.device == registry[i].name) initial.device = static_cast<int>(i);
  const bool custom_pathway = opt.session.pathway != std::to_string(initial.pathway);
  GameFlowSettings fs;
  fs.countdown_s = g.countdown_s;
  fs.pathway_count = kBuiltinPathwayCount;
  fs.seed = opt.session.seed;
  fs.device_count = static_cast<int>(registry.size());
  GameFlow flow(fs, initial);
  const bool fixed = opt.ticks_per_frame > 0;

  auto config_for = [&](Method m) {
    SessionOptions so = opt.session;
    if (!(custom_pathway && flow.selection().pathway == initial.pathway))
      so.pathway = std::to_string(flow.selection().pathway);
    so.method = std::string(method_name(m));
    return so.build();
  };

  // The menu's preview: the selected pathway, not stepped.
  std::unique_ptr<Session> preview;
  int preview_pathway = -1;
  Method preview_method = initial.method;
  auto build_preview = [&] {
    preview = std::make_unique<Session>(config_for(flow.selection().method));
    preview_pathway = flow.selection().pathway;
    preview_method = flow.selection().method;
  };
  build_preview();

  std::unique_ptr<Run> run;
  std::string message;            // one line on the menu: why a run could not start
  std::string last_recording;     // shown on the results screen
  bool printed_rt = false;
  std::uint64_t total_missed = 0, total_ticks = 0;
  bool stepping = false;          // the run's session is being stepped
  Command pending;                // stepped mode: applied with the next tick
  int w = 0, h = 0;
  win.drawable_size(&w, &h);
  render::Scene scene;  // the last frame's scene (kept while the first snapshot is awaited)
  // The haptic rate over the last ~0.5 s, from the snapshot's tick counts.
  auto rate_t = Clock::now();
  std::uint64_t rate_tick = 0;
  double rate_hz = std::numeric_limits<double>::quiet_NaN();

  auto fail = [&](const std::string& why) {
    message = why;
    std::printf("play: %s\n", why.c_str());
  };

  // Stops the run's stepping and finishes its recording.
  auto end_run = [&] {
    stepping = false;
    if (!run) return;
    if (run->haptic) {
      run->haptic->stop();
      const LoopCounters& c = run->haptic->timing().counters;
      total_missed += c.missed_deadlines;
      total_ticks += c.ticks;
      std::printf("play: run %d: %llu haptic ticks, missed deadlines %llu (%.4f %%), overruns %llu\n", flow.runs(),
                  static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(c.missed_deadlines),
                  run->haptic->timing().missed_percent(), static_cast<unsigned long long>(c.overruns));
    }
    if (run->recorder) {
      try {
        const RecordingSummary r = run->recorder->close(run->sink.get());
        last_recording = r.complete ? r.path : r.describe();
        std::printf("play: %s\n", r.describe().c_str());
      } catch (const InputError& e) {
        last_recording = std::string("recording failed: ") + e.what();
        fail(last_recording);
      }
      run->recorder.reset();
    }
  };

  // Effect::NewSession: the session and device of the next run; false (with a message) when the
  // device cannot be built.
  auto new_run = [&]() -> bool {
    end_run();
    run.reset();
    auto r = std::make_unique<Run>();
    r->device_name = registry[static_cast<std::size_t>(flow.selection().device)].name;
    r->method_label = flow.selection().blind ? "blind" : std::string(method_name(flow.run_method()));
    try {
      r->cfg = config_for(flow.run_method());
      r->cfg.input = find_device(r->device_name).input;
      r->session = std::make_unique<Session>(r->cfg);
      DeviceOptions d;
      d.session = r->session.get();
      // Run k's device randomness: seed + k (a restart is a new attempt, the wire walk the same).
      d.seed = r->cfg.seed + static_cast<std::uint64_t>(flow.runs());
      d.follower = opt.follower;
      d.participant = g.participant;
      d.w5d.address = g.w5d_address;
      d.view = view_of(render::default_camera(r->cfg.pathway, w, h));
      d.mouse = g.mouse;
      d.gamepad = g.gamepad;
      // The W5D connects and homes in its constructor (seconds): say so before the window stalls.
      if (r->device_name == "w5d") {
        std::printf("play: w5d: connecting and homing...\n");
        std::fflush(stdout);
      }
      r->device = make_device(r->device_name, d);
    } catch (const std::exception& e) {
      // "--device NAME: why" from the factory: in the game the device is named once.
      std::string why = e.what();
      const std::string prefix = "--device " + r->device_name + ": ";
      if (why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
      fail(r->device_name + ": " + why);
      return false;
    }
    r->interactive = dynamic_cast<InteractiveDevice*>(r->device.get());
    r->caps = r->device->capabilities();
    run = std::move(r);
    message.clear();
    return true;
  };

  // Effect::BeginRun: the recording, then the haptic thread (or the stepped mode).
  auto begin_run = [&]() -> bool {
    if (!run) return false;
    try {
      if (g.record) {
        const std::uint64_t dseed = run->cfg.seed + static_cast<std::uint64_t>(flow.runs());
        run->recorder = std::make_unique<PlayRecorder>(run->cfg, run->method_label, g.record_dir, run->device_name,
                                                       play_device_settings(opt, run->device_name, dseed));
        std::printf("play: run %d: %s, recording to %s\n", flow.runs(), run->device_name.c_str(),
                    run->recorder->path().c_str());
      }
      if (!fixed) {
        HapticSettings hs;
        hs.spin_ns = std::llround(g.haptic_spin_us * 1e3);
        hs.fifo = g.haptic_fifo;
        hs.fifo_priority = g.haptic_priority;
        hs.lock_memory = g.haptic_lock_memory;
        if (run->recorder) {
          run->sink = std::make_unique<RecordQueueSink>();
          hs.sink = run->sink.get();
        }
        // The frame until the thread's first snapshot: the session as it starts.
        scene = render::scene_from(*run->session, run->session->last(), {}, w, h);
        rate_t = Clock::now();
        rate_tick = 0;
        rate_hz = std::numeric_limits<double>::quiet_NaN();
        run->haptic = std::make_unique<HapticThread>(std::move(run->session), *run->device, hs);
        const RealtimeStatus rt = run->haptic->start();
        if (!printed_rt) std::printf("play: haptic thread: %s\n", rt.describe().c_str());
        printed_rt = true;
      }
    } catch (const std::exception& e) {
      fail(e.what());
      return false;
    }
    stepping = true;
    return true;
  };

  std::function<void(Effect)> apply = [&](Effect e) {
    switch (e) {
      case Effect::NewSession:
        if (!new_run()) apply(flow.abort_to_menu());
        break;
      case Effect::BeginRun:
        if (!begin_run()) {
          apply(flow.abort_to_menu());
          run.reset();
        }
        break;
      case Effect::Pause:
        if (run && run->haptic) run->haptic->post(HapticCommand::pause());
        else pending.kind = CommandKind::Pause;
        break;
      case Effect::Resume:
        if (run && run->haptic) run->haptic->post(HapticCommand::resume());
        else pending.kind = CommandKind::Resume;
        break;
      case Effect::EndRun: end_run(); break;
      case Effect::Quit:
      case Effect::None: break;
    }
  };
  if (opt.autostart) apply(flow.handle(Action::Start));

  const auto t0 = Clock::now();
  auto last = t0;
  long frames = 0;
  render::Image shot;
  auto handle_snap = std::make_unique<HapticSnapshot>();  // ~25 kB: not on the stack
  bool relative_mouse = false;
  bool quit = false;
  while (!quit) {
    const bool live = flow.state() == GameState::Running && !flow.paused() && stepping;
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
      if (ev.type == SDL_QUIT) quit = true;
      if (ev.type == SDL_KEYDOWN && !ev.key.repeat) apply(flow.handle(action_for_key(ev.key.keysym.sym)));
      // The interactive device gets the events of a live run (arrows, PageUp/PageDown, the mouse…).
      if (live && run && run->interactive) run->interactive->feed(ev);
    }
    if (flow.state() == GameState::Quit) quit = true;
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    win.drawable_size(&w, &h);
    apply(flow.advance(fixed ? opt.ticks_per_frame * 0.001 : dt));
    if (run && run->interactive && flow.state() == GameState::Running && !flow.paused() && stepping)
      run->interactive->update(dt);

    // Relative mouse mode while the mouse drives a live run; the cursor is free in menus, pause
    // and results.
    const bool want_relative = flow.state() == GameState::Running && !flow.paused() && stepping && run &&
                               run->device_name == "mouse";
    if (want_relative != relative_mouse) {
      SDL_SetRelativeMouseMode(want_relative ? SDL_TRUE : SDL_FALSE);
      relative_mouse = want_relative;
    }

    // The menu previews the selected pathway.
    if (flow.state() == GameState::Menu &&
        (preview_pathway != flow.selection().pathway || preview_method != flow.selection().method)) {
      try {
        build_preview();
      } catch (const std::exception& e) {
        fail(e.what());
      }
    }

    // This frame's state: from the haptic thread's snapshot, or stepped here.
    render::HudContext hc;
    hc.blind = flow.selection().blind && flow.state() != GameState::Menu;
    if (flow.paused()) hc.status = "PAUSED";
    else if (flow.state() == GameState::Menu) hc.status = "MENU";
    else if (flow.state() == GameState::Countdown) hc.status = "GET READY";
    bool contact = false;  // the ring touches the wire this frame
    double penetration_mm = 0.0;  // how deep, for the buzz's loudness
    std::optional<LoopCounters> timing;
    if (stepping && run && run->haptic) {
      const HapticSnapshot& snap = run->haptic->snapshot();
      if (const double span = std::chrono::duration<double>(now - rate_t).count(); span >= 0.5 && snap.valid) {
        rate_hz = double(snap.tick - std::min(rate_tick, snap.tick)) / span;
        rate_t = now;
        rate_tick = snap.tick;
      }
      if (run->recorder) run->recorder->drain(*run->sink);
      if (snap.valid) {
        hc.haptic_rate_hz = rate_hz;
        // A device without actuators renders nothing: the constraint's wrench acts on the
        // simulated handle inside the step, and that is what the gauges show.
        const HapticSnapshot* shown = &snap;
        if (run->caps.actuated_dof == 0) {
          *handle_snap = snap;
          handle_snap->rendered_wrench = snap.constraint_wrench;
          shown = handle_snap.get();
        }
        scene = render::scene_from(*shown, run->cfg, hc, w, h);
        contact = snap.contact.contact;
        penetration_mm = snap.contact.penetration;
        timing = snap.timing;
        if (snap.phase == Phase::Completed || snap.phase == Phase::TimedOut) apply(flow.session_finished());
      }
      if (!run->haptic->running() && flow.state() == GameState::Running) apply(flow.session_finished());
    } else {
      if (stepping && run && run->session) {
        Session& s = *run->session;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        TickInput in;
        for (int i = 0; i < opt.ticks_per_frame && !s.finished(); ++i) {
          // The haptic thread's exchange, on this thread: the device's sample, a faulted pose as NaN.
          const DeviceSample sample = run->device->exchange(run->wrench);
          in.pose = sample.pose;
          in.buttons = sample.buttons;
          if (sample.fault != DeviceFault::None) in.pose.p = Vec3::Constant(nan);
          in.command = pending;
          pending = {};
          const TickOutput& out = s.step(in);
          run->wrench = saturate(out.wrench, run->caps, out.tool.q);
          if (run->recorder) run->recorder->push_waiting(make_tick_record(in, out));
        }
        if (s.finished()) apply(flow.session_finished());
      }
      const Session& s = flow.state() == GameState::Menu || !run ? *preview : run->session_view();
      scene = render::scene_from(s, s.last(), hc, w, h);
      contact = s.last().contact.contact && flow.state() == GameState::Running;
      penetration_mm = s.last().contact.penetration;
    }
    if (timing) scene.hud.push_back({"missed", std::to_string(timing->missed_deadlines) + " deadlines"});

    // The buzz sounds while the ring touches the wire in a live run (silent when paused, in menus
    // and on the results screen), louder and harsher the deeper the contact.
    const bool buzz = contact && !flow.paused() && flow.state() == GameState::Running;
    buzzer->set_contact(buzz, buzz ? buzz_intensity_from_penetration(penetration_mm) : 0.0);

    if (flow.state() == GameState::Menu) {
      scene.overlay_title = "steadyhand";
      const std::string path_name = preview->config().pathway.name;
      scene.overlay = {
          "pathway   <  " + std::to_string(flow.selection().pathway) + ": " + path_name + "  >   (Left/Right)",
          std::string("method    <  ") + (flow.selection().blind ? "blind" : std::string(method_name(flow.selection().method))) +
              "  >   (Up/Down, B: blind)",
          std::string("device    <  ") + registry[static_cast<std::size_t>(flow.selection().device)].name +
              "  >   (D / S)",
          "",
          "Enter: start      H: help      Esc: quit"};
      if (!message.empty()) scene.overlay.push_back("! " + message);
    } else if (flow.state() == GameState::Countdown) {
      scene.banner = std::to_string(static_cast<int>(std::ceil(std::max(flow.countdown_left(), 0.001))));
    } else if (flow.state() == GameState::Results && run) {
      const Session& s = run->session_view();
      const Metrics& m = s.metrics();
      const bool done = s.phase() == Phase::Completed;
      scene.overlay_title = done ? "Completed in " + fmt("%.2f s", m.completion_s) : "Timed out";
      scene.overlay = {"method            " + flow.shown_method(),
                       "device            " + run->device_name,
                       "mean separation   " + fmt("%.2f mm", m.mean_separation_mm()),
                       "contact           " + fmt("%.1f %%", m.contact_percent()),
                       "mean power        " + fmt("%.3f mW", m.mean_power_mW()),
                       "energy absorbed   " + fmt("%.2f mJ", m.energy_absorbed_mJ),
                       "peak force        " + fmt("%.2f N", m.peak_force_N),
                       "",
                       g.record ? "recorded  " + last_recording : "not recorded (--no-record)",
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
  end_run();
  if (relative_mouse) SDL_SetRelativeMouseMode(SDL_FALSE);
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("play: %ld frames in %.2f s (%.1f fps), state %s\n", frames, elapsed, double(frames) / elapsed,
              game_state_name(flow.state()));
  if (total_ticks > 0)
    std::printf("play: haptic thread: %llu ticks, missed deadlines %llu\n", static_cast<unsigned long long>(total_ticks),
                static_cast<unsigned long long>(total_missed));
  if (!opt.screenshot.empty()) std::printf("play: screenshot %s\n", opt.screenshot.c_str());
  return 0;
}

}  // namespace sh
