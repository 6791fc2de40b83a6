// The windowed game loop: events → game flow → device → haptic thread → snapshot → scene →
// renderer → swap.
//
// Each run builds its session, its device (make_device: any device of the device layer) and a
// HapticThread that owns the session and steps it at 1 kHz against the device; the main loop
// only feeds the interactive devices (mouse, gamepad, 3-D mouse) from SDL events, reads the
// thread's latest snapshot to draw it, posts pause/resume as haptic commands, and drains the
// thread's tick records into the run's recording.
//
// With --ticks-per-frame N > 0 there is no haptic thread: the main thread runs the thread's own
// tick (HapticTick, untimed) N times a frame, so frames are reproducible (tests).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"
#include "steadyhand/devices/interactive_device.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/game/buzzer.hpp"
#include "steadyhand/game/game_flow.hpp"
#include "steadyhand/game/input_map.hpp"
#include "steadyhand/game/play.hpp"
#include "steadyhand/game/play_recording.hpp"
#include "steadyhand/game/play_stepped.hpp"
#include "steadyhand/game/play_text.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/game/snapshot.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/render/window.hpp"

#include <SDL.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <span>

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
  std::string method_label;          // the method's name, or "blind"
  std::unique_ptr<Session> session;  // ours until the haptic thread takes it at BeginRun
  std::unique_ptr<Device> device;
  InteractiveDevice* interactive = nullptr;
  DeviceCapabilities caps;
  std::unique_ptr<HapticTick> stepped;  // stepped mode: the tick the main thread runs
  std::unique_ptr<RecordQueueSink> sink;
  std::unique_ptr<PlayRecorder> recorder;
  std::unique_ptr<HapticThread> haptic;

  /// The session while no thread steps it.
  const Session& session_view() const { return haptic ? haptic->session() : *session; }
};

/// What the frame shows of the ring on the wire, for the buzz.
struct Touch {
  bool contact = false;         // the ring touches the wire this frame
  double penetration_mm = 0.0;  // how deep, for the buzz's loudness
};

/// The sound. No audio device is not an error: say why.
std::unique_ptr<Buzzer> open_buzzer(const GameSettings& g) {
  BuzzerSettings bs;
  bs.enabled = g.audio_enabled;
  bs.volume = g.audio_volume;
  std::unique_ptr<Buzzer> buzzer = Buzzer::open(bs);
  if (buzzer->available())
    std::printf("play: sound: %s\n", buzzer->driver().c_str());
  else if (g.audio_enabled)
    std::printf("play: no sound: %s\n", buzzer->why().c_str());
  return buzzer;
}

render::RendererOptions renderer_options(const GameSettings& g, const render::Window& win) {
  render::RendererOptions ro;
  // Auto (0): 4× MSAA on a GPU; none on Mesa's software rasterisers, where 4× MSAA costs about 2.5×
  // the frame time (bench-render) and the display rate matters more.
  const std::string gl = win.description();
  const bool software = gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
  ro.samples = g.samples > 0 ? g.samples : (software ? 1 : 4);
  return ro;
}

/// The menu's first selection. It cycles the built-in pathways; a pathway file given with
/// --pathway is entry 1's replacement only when it is not a number. The devices are the
/// registry's, in its order.
GameSelection initial_selection(const PlayOptions& opt, std::span<const DeviceEntry> registry) {
  GameSelection initial;
  initial.method = method_option(opt.session.method);
  initial.blind = opt.settings.blind;
  try {
    initial.pathway = std::stoi(opt.session.pathway);
  } catch (...) {
    initial.pathway = 1;
  }
  for (std::size_t i = 0; i < registry.size(); ++i)
    if (opt.settings.device == registry[i].name) initial.device = static_cast<int>(i);
  return initial;
}

GameFlowSettings flow_settings(const PlayOptions& opt, std::span<const DeviceEntry> registry) {
  GameFlowSettings fs;
  fs.countdown_s = opt.settings.countdown_s;
  fs.pathway_count = kBuiltinPathwayCount;
  fs.seed = opt.session.seed;
  fs.device_count = static_cast<int>(registry.size());
  return fs;
}

/// The window's game: its state is the members, each transition of the flow a method.
class PlayLoop {
 public:
  explicit PlayLoop(const PlayOptions& opt);
  /// Runs until quit, --seconds or --frames; returns the exit code.
  int run();

 private:
  // The flow's effects.
  void apply(Effect e);
  bool new_run();
  bool begin_run();
  void end_run();
  void fail(const std::string& why);

  // Starting and ending a run.
  SessionConfig config_for(Method m) const;
  DeviceOptions device_options(const Run& r) const;
  void start_recording();
  void start_haptic_thread();
  void stop_haptic_thread();
  void close_recording();

  // One frame.
  void frame();
  bool live() const noexcept;
  void handle_events();
  void update_mouse_mode();
  void refresh_preview();
  void build_preview();
  Touch scene_from_thread(render::HudContext hc, Clock::time_point now);
  Touch scene_from_session(const render::HudContext& hc);
  void step_frame();
  void add_panels();
  MenuText menu_text() const;
  ResultsText results_text() const;
  void present();
  int finish();

  const PlayOptions& opt_;
  const GameSettings& g_;
  render::Window win_;
  std::unique_ptr<Buzzer> buzzer_;  // after the window, so it closes first
  render::Renderer renderer_;
  const std::span<const DeviceEntry> registry_;
  const GameSelection initial_;
  const bool custom_pathway_;
  GameFlow flow_;
  const bool fixed_;  // stepped mode: --ticks-per-frame

  // The menu's preview: the selected pathway, not stepped.
  std::unique_ptr<Session> preview_;
  int preview_pathway_ = -1;
  Method preview_method_;

  std::unique_ptr<Run> run_;
  std::string message_;         // one line on the menu: why a run could not start
  std::string last_recording_;  // shown on the results screen
  bool printed_rt_ = false;
  std::uint64_t total_missed_ = 0, total_ticks_ = 0;
  bool stepping_ = false;  // the run's session is being stepped
  Command pending_;        // stepped mode: applied with the next tick
  int w_ = 0, h_ = 0;
  render::Scene scene_;  // the last frame's scene (kept while the first snapshot is awaited)
  // The haptic rate over the last ~0.5 s, from the snapshot's tick counts.
  Clock::time_point rate_t_ = Clock::now();
  std::uint64_t rate_tick_ = 0;
  double rate_hz_ = std::numeric_limits<double>::quiet_NaN();

  Clock::time_point t0_, last_;
  long frames_ = 0;
  render::Image shot_;
  std::unique_ptr<HapticSnapshot> handle_snap_ = std::make_unique<HapticSnapshot>();  // ~25 kB: not on the stack
  bool relative_mouse_ = false;
  bool quit_ = false;
};

PlayLoop::PlayLoop(const PlayOptions& opt)
    : opt_(opt),
      g_(opt.settings),
      win_("steadyhand", g_.width, g_.height),
      buzzer_(open_buzzer(g_)),
      renderer_(renderer_options(g_, win_)),
      registry_(device_registry()),
      initial_(initial_selection(opt, registry_)),
      custom_pathway_(opt.session.pathway != std::to_string(initial_.pathway)),
      flow_(flow_settings(opt, registry_), initial_),
      fixed_(opt.ticks_per_frame > 0),
      preview_method_(initial_.method) {
  std::printf("play: %s\n", win_.description().c_str());
  build_preview();
  win_.drawable_size(&w_, &h_);
}

SessionConfig PlayLoop::config_for(Method m) const {
  SessionOptions so = opt_.session;
  if (!(custom_pathway_ && flow_.selection().pathway == initial_.pathway))
    so.pathway = std::to_string(flow_.selection().pathway);
  so.method = std::string(method_name(m));
  return so.build();
}

void PlayLoop::build_preview() {
  preview_ = std::make_unique<Session>(config_for(flow_.selection().method));
  preview_pathway_ = flow_.selection().pathway;
  preview_method_ = flow_.selection().method;
}

void PlayLoop::fail(const std::string& why) {
  message_ = why;
  std::printf("play: %s\n", why.c_str());
}

void PlayLoop::apply(Effect e) {
  switch (e) {
    case Effect::NewSession:
      if (!new_run()) apply(flow_.abort_to_menu());
      break;
    case Effect::BeginRun:
      if (!begin_run()) {
        apply(flow_.abort_to_menu());
        run_.reset();
      }
      break;
    case Effect::Pause:
      if (run_ && run_->haptic)
        run_->haptic->post(HapticCommand::pause());
      else
        pending_.kind = CommandKind::Pause;
      break;
    case Effect::Resume:
      if (run_ && run_->haptic)
        run_->haptic->post(HapticCommand::resume());
      else
        pending_.kind = CommandKind::Resume;
      break;
    case Effect::EndRun:
      end_run();
      break;
    case Effect::Quit:
    case Effect::None:
      break;
  }
}

// Effect::NewSession: the session and device of the next run; false (with a message) when the
// device cannot be built.
bool PlayLoop::new_run() {
  end_run();
  run_.reset();
  auto r = std::make_unique<Run>();
  r->device_name = registry_[static_cast<std::size_t>(flow_.selection().device)].name;
  r->method_label = flow_.selection().blind ? "blind" : std::string(method_name(flow_.run_method()));
  try {
    r->cfg = config_for(flow_.run_method());
    r->cfg.input = find_device(r->device_name).input;
    r->session = std::make_unique<Session>(r->cfg);
    r->device = make_device(r->device_name, device_options(*r));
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
  run_ = std::move(r);
  message_.clear();
  return true;
}

DeviceOptions PlayLoop::device_options(const Run& r) const {
  DeviceOptions d;
  d.session = r.session.get();
  // Run k's device randomness: seed + k (a restart is a new attempt, the wire walk the same).
  d.seed = r.cfg.seed + static_cast<std::uint64_t>(flow_.runs());
  d.follower = opt_.follower;
  d.participant = g_.participant;
  d.w5d.address = g_.w5d_address;
  d.view = view_of(render::default_camera(r.cfg.pathway, w_, h_));
  d.mouse = g_.mouse;
  d.gamepad = g_.gamepad;
  // The W5D connects and homes in its constructor (seconds): say so before the window stalls.
  if (r.device_name == "w5d") {
    std::printf("play: w5d: connecting and homing...\n");
    std::fflush(stdout);
  }
  return d;
}

// Effect::BeginRun: the recording, then the haptic thread (or the stepped mode's tick).
bool PlayLoop::begin_run() {
  if (!run_) return false;
  try {
    if (g_.record) start_recording();
    if (fixed_)
      run_->stepped = std::make_unique<HapticTick>(*run_->session, *run_->device);
    else
      start_haptic_thread();
  } catch (const std::exception& e) {
    fail(e.what());
    return false;
  }
  stepping_ = true;
  return true;
}

void PlayLoop::start_recording() {
  const std::uint64_t dseed = run_->cfg.seed + static_cast<std::uint64_t>(flow_.runs());
  run_->recorder = std::make_unique<PlayRecorder>(run_->cfg, run_->method_label, g_.record_dir, run_->device_name,
                                                  play_device_settings(opt_, run_->device_name, dseed));
  std::printf("play: run %d: %s, recording to %s\n", flow_.runs(), run_->device_name.c_str(),
              run_->recorder->path().c_str());
}

void PlayLoop::start_haptic_thread() {
  HapticSettings hs;
  hs.spin_ns = std::llround(g_.haptic_spin_us * 1e3);
  hs.fifo = g_.haptic_fifo;
  hs.fifo_priority = g_.haptic_priority;
  hs.lock_memory = g_.haptic_lock_memory;
  if (run_->recorder) {
    run_->sink = std::make_unique<RecordQueueSink>();
    hs.sink = run_->sink.get();
  }
  // The frame until the thread's first snapshot: the session as it starts.
  scene_ = render::scene_from(*run_->session, run_->session->last(), {}, w_, h_);
  rate_t_ = Clock::now();
  rate_tick_ = 0;
  rate_hz_ = std::numeric_limits<double>::quiet_NaN();
  run_->haptic = std::make_unique<HapticThread>(std::move(run_->session), *run_->device, hs);
  const RealtimeStatus rt = run_->haptic->start();
  if (!printed_rt_) std::printf("play: haptic thread: %s\n", rt.describe().c_str());
  printed_rt_ = true;
}

// Stops the run's stepping and finishes its recording.
void PlayLoop::end_run() {
  stepping_ = false;
  if (!run_) return;
  if (run_->haptic) stop_haptic_thread();
  if (run_->recorder) close_recording();
}

void PlayLoop::stop_haptic_thread() {
  run_->haptic->stop();
  const LoopCounters& c = run_->haptic->timing().counters;
  total_missed_ += c.missed_deadlines;
  total_ticks_ += c.ticks;
  std::printf("play: run %d: %llu haptic ticks, missed deadlines %llu (%.4f %%), overruns %llu\n", flow_.runs(),
              static_cast<unsigned long long>(c.ticks), static_cast<unsigned long long>(c.missed_deadlines),
              run_->haptic->timing().missed_percent(), static_cast<unsigned long long>(c.overruns));
}

void PlayLoop::close_recording() {
  try {
    // What the run measured, and how well the haptic loop (if one ran) kept time.
    std::optional<RunSummary> summary;
    if (run_->haptic || run_->session) {
      summary = run_summary(run_->session_view());
      if (run_->haptic) summary->timing = loop_timing_summary(run_->haptic->timing());
    }
    const RecordingSummary r = run_->recorder->close(run_->sink.get(), summary);
    last_recording_ = r.complete ? r.path : r.describe();
    std::printf("play: %s\n", r.describe().c_str());
  } catch (const InputError& e) {
    last_recording_ = std::string("recording failed: ") + e.what();
    fail(last_recording_);
  }
  run_->recorder.reset();
}

int PlayLoop::run() {
  if (opt_.autostart) apply(flow_.handle(Action::Start));
  t0_ = Clock::now();
  last_ = t0_;
  while (!quit_) frame();
  return finish();
}

bool PlayLoop::live() const noexcept { return flow_.state() == GameState::Running && !flow_.paused() && stepping_; }

void PlayLoop::frame() {
  handle_events();
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  win_.drawable_size(&w_, &h_);
  apply(flow_.advance(fixed_ ? opt_.ticks_per_frame * 0.001 : dt));
  if (run_ && run_->interactive && live()) run_->interactive->update(dt);
  update_mouse_mode();
  refresh_preview();

  // This frame's state: from the haptic thread's snapshot, or stepped here.
  render::HudContext hc;
  hc.blind = flow_.selection().blind && flow_.state() != GameState::Menu;
  hc.status = hud_status(flow_.state(), flow_.paused());
  const Touch touch = stepping_ && run_ && run_->haptic ? scene_from_thread(hc, now) : scene_from_session(hc);

  // The buzz sounds while the ring touches the wire in a live run (silent when paused, in menus
  // and on the results screen), louder and harsher the deeper the contact.
  const bool buzz = touch.contact && !flow_.paused() && flow_.state() == GameState::Running;
  buzzer_->set_contact(buzz, buzz ? buzz_intensity_from_penetration(touch.penetration_mm) : 0.0);
  add_panels();
  present();
}

void PlayLoop::handle_events() {
  const bool was_live = live();
  SDL_Event ev;
  while (SDL_PollEvent(&ev)) {
    if (ev.type == SDL_QUIT) quit_ = true;
    if (ev.type == SDL_KEYDOWN && !ev.key.repeat) apply(flow_.handle(action_for_key(ev.key.keysym.sym)));
    // The interactive device gets the events of a live run (arrows, PageUp/PageDown, the mouse…).
    if (was_live && run_ && run_->interactive) run_->interactive->feed(ev);
  }
  if (flow_.state() == GameState::Quit) quit_ = true;
}

// Relative mouse mode while the mouse drives a live run; the cursor is free in menus, pause and
// results.
void PlayLoop::update_mouse_mode() {
  const bool want_relative = live() && run_ && run_->device_name == "mouse";
  if (want_relative != relative_mouse_) {
    SDL_SetRelativeMouseMode(want_relative ? SDL_TRUE : SDL_FALSE);
    relative_mouse_ = want_relative;
  }
}

// The menu previews the selected pathway.
void PlayLoop::refresh_preview() {
  if (flow_.state() != GameState::Menu ||
      (preview_pathway_ == flow_.selection().pathway && preview_method_ == flow_.selection().method))
    return;
  try {
    build_preview();
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

Touch PlayLoop::scene_from_thread(render::HudContext hc, Clock::time_point now) {
  const HapticSnapshot& snap = run_->haptic->snapshot();
  if (const double span = std::chrono::duration<double>(now - rate_t_).count(); span >= 0.5 && snap.valid) {
    rate_hz_ = double(snap.tick - std::min(rate_tick_, snap.tick)) / span;
    rate_t_ = now;
    rate_tick_ = snap.tick;
  }
  if (run_->recorder) run_->recorder->drain(*run_->sink);
  Touch touch;
  if (snap.valid) {
    hc.haptic_rate_hz = rate_hz_;
    // A device without actuators renders nothing: the constraint's wrench acts on the simulated
    // handle inside the step, and that is what the gauges show.
    const HapticSnapshot* shown = &snap;
    if (run_->caps.actuated_dof == 0) {
      *handle_snap_ = snap;
      handle_snap_->rendered_wrench = snap.constraint_wrench;
      shown = handle_snap_.get();
    }
    scene_ = render::scene_from(*shown, run_->cfg, hc, w_, h_);
    scene_.hud.push_back({"missed", missed_deadlines_text(snap.timing.missed_deadlines)});
    touch = {snap.contact.contact, snap.contact.penetration};
    if (snap.phase == Phase::Completed || snap.phase == Phase::TimedOut) apply(flow_.session_finished());
  }
  if (!run_->haptic->running() && flow_.state() == GameState::Running) apply(flow_.session_finished());
  return touch;
}

Touch PlayLoop::scene_from_session(const render::HudContext& hc) {
  if (stepping_ && run_ && run_->session) step_frame();
  const Session& s = flow_.state() == GameState::Menu || !run_ ? *preview_ : run_->session_view();
  scene_ = render::scene_from(s, s.last(), hc, w_, h_);
  return {s.last().contact.contact && flow_.state() == GameState::Running, s.last().contact.penetration};
}

// Stepped mode: this frame's ticks, on this thread, each recorded as the haptic thread's would be.
void PlayLoop::step_frame() {
  Run& r = *run_;
  run_stepped_frame(*r.stepped, opt_.ticks_per_frame, pending_, [&r](const HapticTickRecord& rec) {
    if (r.recorder) r.recorder->push_waiting(rec.replay);
  });
  if (r.session->finished()) apply(flow_.session_finished());
}

MenuText PlayLoop::menu_text() const {
  const GameSelection& sel = flow_.selection();
  MenuText m;
  m.pathway = sel.pathway;
  m.pathway_name = preview_->config().pathway.name;
  m.method = sel.blind ? "blind" : std::string(method_name(sel.method));
  m.device = registry_[static_cast<std::size_t>(sel.device)].name;
  m.message = message_;
  return m;
}

ResultsText PlayLoop::results_text() const {
  const Session& s = run_->session_view();
  ResultsText r;
  r.completed = s.phase() == Phase::Completed;
  r.metrics = s.metrics();
  r.method = flow_.shown_method();
  r.device = run_->device_name;
  r.recorded = g_.record;
  r.recording = last_recording_;
  return r;
}

// The panels over the scene: the menu, the countdown, the results, the help.
void PlayLoop::add_panels() {
  if (flow_.state() == GameState::Menu) {
    scene_.overlay_title = "steadyhand";
    scene_.overlay = menu_lines(menu_text());
  } else if (flow_.state() == GameState::Countdown) {
    scene_.banner = countdown_banner(flow_.countdown_left());
  } else if (flow_.state() == GameState::Results && run_) {
    const ResultsText r = results_text();
    scene_.overlay_title = results_title(r);
    scene_.overlay = results_lines(r);
  }
  if (flow_.help_visible()) {
    scene_.overlay_title = "Keys";
    scene_.overlay = help_lines();
    scene_.banner.clear();
  }
}

// Draws the frame; at the end (quit, --seconds, --frames) writes the screenshot; then swaps.
void PlayLoop::present() {
  renderer_.draw(scene_);
  ++frames_;
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
  if ((opt_.seconds > 0 && elapsed >= opt_.seconds) || (opt_.frames > 0 && frames_ >= opt_.frames)) quit_ = true;
  if (quit_ && !opt_.screenshot.empty()) {
    // The back buffer, before the swap: what the player would have seen next.
    renderer_.read_pixels(w_, h_, shot_);
    render::write_png(opt_.screenshot, shot_);
  }
  win_.swap();
}

int PlayLoop::finish() {
  end_run();
  if (relative_mouse_) SDL_SetRelativeMouseMode(SDL_FALSE);
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
  std::printf("play: %ld frames in %.2f s (%.1f fps), state %s\n", frames_, elapsed, double(frames_) / elapsed,
              game_state_name(flow_.state()));
  if (total_ticks_ > 0)
    std::printf("play: haptic thread: %llu ticks, missed deadlines %llu\n",
                static_cast<unsigned long long>(total_ticks_), static_cast<unsigned long long>(total_missed_));
  if (!opt_.screenshot.empty()) std::printf("play: screenshot %s\n", opt_.screenshot.c_str());
  return 0;
}

}  // namespace

std::vector<std::pair<std::string, double>> play_device_settings(const PlayOptions& opt, const std::string& device,
                                                                 std::uint64_t device_seed) {
  const GameSettings& g = opt.settings;
  std::vector<std::pair<std::string, double>> s = {{"device_seed", static_cast<double>(device_seed)}};
  if (device == "scripted") s.emplace_back("participant", g.participant);
  if (device == "mouse")
    s.insert(s.end(), {{"mm_per_px", g.mouse.mm_per_px},
                       {"wheel_mm", g.mouse.wheel_mm},
                       {"rad_per_px", g.mouse.rad_per_px},
                       {"nudge_mm", g.mouse.nudge_mm},
                       {"depth_step_mm", g.mouse.depth_step_mm}});
  if (device == "gamepad")
    s.insert(s.end(), {{"dead_zone", g.gamepad.dead_zone},
                       {"exponent", g.gamepad.exponent},
                       {"max_speed_mm_s", g.gamepad.max_speed_mm_s},
                       {"max_depth_speed_mm_s", g.gamepad.max_depth_speed_mm_s},
                       {"max_tilt_rate_rad_s", g.gamepad.max_tilt_rate_rad_s}});
  if (device == "follower" || device == "handle-follower")
    s.insert(s.end(), {{"speed_mm_s", opt.follower.speed_mm_s},
                       {"lateral_offset_mm", opt.follower.lateral_offset_mm},
                       {"wobble_mm", opt.follower.wobble_mm},
                       {"tilt_rad", opt.follower.tilt_rad}});
  return s;
}

int play_window(const PlayOptions& opt) {
  PlayLoop loop(opt);
  return loop.run();
}

}  // namespace sh
