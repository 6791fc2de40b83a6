// The replay viewer: events → transport → re-simulation to the transport's tick → scene → HUD with
// the timeline → renderer → swap. The recording is never held whole: ReplayPlayer steps its
// session on from where it stands, and starts again from the first tick to go back.
#include "steadyhand/game/replay_viewer.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/game/scene_from.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/render/window.hpp"
#include "steadyhand/replays/player.hpp"
#include "window_setup.hpp"

#include <SDL.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

namespace sh {

namespace {

// Several keys may share an action: they are listed next to each other and share a help line.
constexpr std::array<ViewerKey, 22> kViewerKeys = {{
    {SDLK_SPACE, ViewerAction::TogglePause, "Space", "pause / play"},
    {SDLK_k, ViewerAction::TogglePause, "K", "pause / play"},
    {SDLK_LEFT, ViewerAction::Back, "Left", "1 s back"},
    {SDLK_RIGHT, ViewerAction::Forward, "Right", "1 s on"},
    {SDLK_DOWN, ViewerAction::BackMore, "Down", "10 s back"},
    {SDLK_UP, ViewerAction::ForwardMore, "Up", "10 s on"},
    {SDLK_COMMA, ViewerAction::TickBack, ",", "one tick back (pauses)"},
    {SDLK_PERIOD, ViewerAction::TickForward, ".", "one tick on (pauses)"},
    {SDLK_HOME, ViewerAction::Start, "Home", "to the first tick"},
    {SDLK_END, ViewerAction::End, "End", "to the last tick"},
    {SDLK_LEFTBRACKET, ViewerAction::Slower, "[", "half the speed"},
    {SDLK_MINUS, ViewerAction::Slower, "-", "half the speed"},
    {SDLK_KP_MINUS, ViewerAction::Slower, "Keypad -", "half the speed"},
    {SDLK_RIGHTBRACKET, ViewerAction::Faster, "]", "twice the speed"},
    {SDLK_EQUALS, ViewerAction::Faster, "=", "twice the speed"},
    {SDLK_PLUS, ViewerAction::Faster, "+", "twice the speed"},
    {SDLK_KP_PLUS, ViewerAction::Faster, "Keypad +", "twice the speed"},
    {SDLK_h, ViewerAction::ToggleHelp, "H", "this help"},
    {SDLK_F1, ViewerAction::ToggleHelp, "F1", "this help"},
    {SDLK_ESCAPE, ViewerAction::Quit, "Esc", "quit"},
    {SDLK_q, ViewerAction::Quit, "Q", "quit"},
    {SDLK_p, ViewerAction::TogglePause, "P", "pause / play"},
}};

}  // namespace

std::span<const ViewerKey> viewer_keys() noexcept { return kViewerKeys; }

ViewerAction viewer_action_for_key(int keycode) noexcept {
  for (const ViewerKey& k : kViewerKeys)
    if (k.keycode == keycode) return k.action;
  return ViewerAction::None;
}

std::vector<std::string> viewer_help_lines() {
  std::vector<std::string> lines;
  std::map<ViewerAction, std::size_t> line_of;
  for (const ViewerKey& k : kViewerKeys) {
    if (const auto it = line_of.find(k.action); it != line_of.end()) {
      std::string& l = lines[it->second];
      l.insert(l.find("  "), std::string(" / ") + k.key_name);
      continue;
    }
    line_of[k.action] = lines.size();
    lines.push_back(std::string(k.key_name) + "  " + k.description);
  }
  // The descriptions in one column.
  std::size_t width = 0;
  for (const std::string& l : lines) width = std::max(width, l.find("  "));
  for (std::string& l : lines) l.insert(l.find("  "), width - l.find("  "), ' ');
  lines.emplace_back("");
  lines.emplace_back("Click or drag the timeline to seek");
  return lines;
}

ReplayTransport::ReplayTransport(std::uint64_t last, std::uint64_t from, double ticks_per_s, bool paused)
    : last_(last), ticks_per_s_(ticks_per_s), tick_(std::min(from, last)), paused_(paused) {}

void ReplayTransport::move_by(double ticks) {
  const double t = std::clamp(static_cast<double>(tick_) + ticks, 0.0, static_cast<double>(last_));
  tick_ = static_cast<std::uint64_t>(std::llround(t));
  carry_ = 0.0;
}

void ReplayTransport::apply(ViewerAction a) {
  switch (a) {
    case ViewerAction::TogglePause:
      // Play at the end starts again, as a video player does.
      if (paused_ && tick_ == last_) tick_ = 0;
      paused_ = !paused_;
      carry_ = 0.0;
      break;
    case ViewerAction::Back:
      move_by(-ticks_per_s_);
      break;
    case ViewerAction::Forward:
      move_by(ticks_per_s_);
      break;
    case ViewerAction::BackMore:
      move_by(-10 * ticks_per_s_);
      break;
    case ViewerAction::ForwardMore:
      move_by(10 * ticks_per_s_);
      break;
    case ViewerAction::TickBack:
      paused_ = true;
      move_by(-1);
      break;
    case ViewerAction::TickForward:
      paused_ = true;
      move_by(1);
      break;
    case ViewerAction::Start:
      seek(0);
      break;
    case ViewerAction::End:
      seek(last_);
      paused_ = true;
      break;
    case ViewerAction::Slower:
      set_speed(speed_ / 2);
      break;
    case ViewerAction::Faster:
      set_speed(speed_ * 2);
      break;
    case ViewerAction::None:
    case ViewerAction::ToggleHelp:
    case ViewerAction::Quit:
      break;
  }
}

void ReplayTransport::seek(std::uint64_t tick) {
  tick_ = std::min(tick, last_);
  carry_ = 0.0;
}

void ReplayTransport::seek_fraction(double f) {
  if (!std::isfinite(f)) return;
  seek(static_cast<std::uint64_t>(std::llround(std::clamp(f, 0.0, 1.0) * static_cast<double>(last_))));
}

void ReplayTransport::advance(double seconds) {
  if (paused_ || !(seconds > 0)) return;
  const double t = carry_ + seconds * speed_ * ticks_per_s_;
  const double whole = std::floor(t);
  carry_ = t - whole;
  const double to = static_cast<double>(tick_) + whole;
  if (to >= static_cast<double>(last_)) {
    tick_ = last_;
    paused_ = true;
    carry_ = 0.0;
  } else {
    tick_ = static_cast<std::uint64_t>(to);
  }
}

void ReplayTransport::set_speed(double speed) {
  if (std::isfinite(speed)) speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
}

double ReplayTransport::fraction() const noexcept {
  return last_ == 0 ? 0.0 : static_cast<double>(tick_) / static_cast<double>(last_);
}

std::string speed_text(double speed) {
  if (speed < 1.0) {
    const double inv = 1.0 / speed;
    if (std::fabs(inv - std::round(inv)) < 1e-9 && inv >= 3) return "1/" + fmt("%.0f", inv) + "x";
  }
  return format_double(speed) + "x";
}

namespace {

// "FRAME:KEY,…" as (frame, key) pairs; a click as "click@F".
std::multimap<long, std::string> parse_keys(const std::string& text) {
  std::multimap<long, std::string> keys;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(',', at);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    const std::size_t colon = item.find(':');
    const auto bad = [&](const std::string& why) { return InputError("--keys: '" + item + "': " + why); };
    if (colon == std::string::npos || colon == 0) throw bad("expected FRAME:KEY");
    long frame = 0;
    try {
      std::size_t used = 0;
      frame = std::stol(item.substr(0, colon), &used);
      if (used != colon || frame < 0) throw bad("the frame must be a whole number >= 0");
    } catch (const std::logic_error&) {
      throw bad("the frame must be a whole number >= 0");
    }
    const std::string key = item.substr(colon + 1);
    if (key.rfind("click@", 0) == 0) {
      const std::optional<double> f = parse_double(key.substr(6));
      if (!f || !(*f >= 0 && *f <= 1)) throw bad("a click's place must be a fraction in [0, 1]");
    } else if (SDL_GetKeyFromName(key.c_str()) == SDLK_UNKNOWN) {
      throw bad("not an SDL key name (Space, Left, Right, Up, Down, Home, End, [, ], H, Q, ...)");
    }
    keys.emplace(frame, key);
  }
  return keys;
}

void push_key(SDL_Keycode key) {
  SDL_Event ev{};
  ev.type = SDL_KEYDOWN;
  ev.key.keysym.sym = key;
  SDL_PushEvent(&ev);
}

void push_click(int x, int y) {
  for (const Uint32 type : {SDL_MOUSEBUTTONDOWN, SDL_MOUSEBUTTONUP}) {
    SDL_Event ev{};
    ev.type = type;
    ev.button.button = SDL_BUTTON_LEFT;
    ev.button.x = x;
    ev.button.y = y;
    SDL_PushEvent(&ev);
  }
}

}  // namespace

void check_viewer_keys(const std::string& keys) { parse_keys(keys); }

namespace {

// --from past the last tick would show the last one as if asked for: refused before any window
// opens, naming how long the recording (or its valid part) lasts, as `replay --render` refuses.
std::uint64_t checked_from(const ReplayViewerOptions& o, const ReplayPlayer& player) {
  const std::uint64_t ticks = player.ticks();
  if (ticks == 0 || o.from <= ticks - 1) return o.from;
  throw InputError("--from " + std::to_string(o.from) + ": past the last tick (" + std::to_string(ticks - 1) + ") of " +
                   o.file + (player.complete() ? ", which lasts " : ", whose valid part lasts ") +
                   format_double(static_cast<double>(ticks) * player.header().config.params.dt) + " s (" +
                   std::to_string(ticks) + " ticks)");
}

}  // namespace

struct ReplayViewer::Impl {
  using Clock = std::chrono::steady_clock;

  const ReplayViewerOptions opt;
  ReplayPlayer player;
  ReplayTransport transport;
  const double dt;
  render::Window win;
  render::Renderer renderer;
  const std::multimap<long, std::string> keys;
  render::Scene scene;
  render::HudItem timeline;  // the last frame's timeline, for the mouse
  render::Image shot;
  std::function<void(long)> hook;
  int w = 0, h = 0;
  long frames = 0;
  bool quit = false, help = false, dragging = false;

  explicit Impl(const ReplayViewerOptions& o)
      : opt(o),
        player(o.file),
        transport(player.ticks() - 1, checked_from(o, player), 1.0 / player.header().config.params.dt, o.paused),
        dt(player.header().config.params.dt),
        win("steadyhand replay", o.settings.width, o.settings.height),
        renderer(renderer_options(o.settings, win)),
        keys(parse_keys(opt.keys)) {
    transport.set_speed(o.speed);
    std::printf("replay: %s\n", win.description().c_str());
    std::printf("replay: %s: %llu ticks (%s s)%s\n", o.file.c_str(), static_cast<unsigned long long>(player.ticks()),
                format_double(static_cast<double>(player.ticks()) * dt).c_str(),
                player.complete() ? "" : ", the valid part of a cut-off or damaged file");
  }

  void scripted(long frame) {
    const auto [a, b] = keys.equal_range(frame);
    for (auto it = a; it != b; ++it) {
      if (it->second.rfind("click@", 0) == 0) {
        const double f = *parse_double(it->second.substr(6));
        const double ppp = pixels_per_point();
        push_click(static_cast<int>(std::lround((timeline.x + f * timeline.w) / ppp)),
                   static_cast<int>(std::lround((timeline.y + timeline.h / 2) / ppp)));
      } else {
        push_key(SDL_GetKeyFromName(it->second.c_str()));
      }
    }
  }

  // The drawable's pixels over the window's points (2 on a HiDPI display, else 1): the mouse
  // comes in points, the layout is in pixels.
  double pixels_per_point() const {
    int ww = 0, wh = 0;
    if (SDL_Window* sw = SDL_GetWindowFromID(win.id())) SDL_GetWindowSize(sw, &ww, &wh);
    return ww > 0 && w > 0 ? double(w) / double(ww) : 1.0;
  }

  // Over the timeline's track, with a margin a finger's width above and below.
  bool on_timeline(double x, double y) const {
    const float m = 14.0f * std::clamp(float(h) / 720.0f, 0.6f, 2.5f);
    return timeline.w > 0 && x >= timeline.x - m && x <= timeline.x + timeline.w + m && y >= timeline.y - m &&
           y <= timeline.y + timeline.h + m;
  }
  void seek_to_x(double x) { transport.seek_fraction((x - timeline.x) / timeline.w); }

  void handle_events() {
    const double ppp = pixels_per_point();
    SDL_Event ev;
    while (SDL_PollEvent(&ev)) {
      if (ev.type == SDL_QUIT) quit = true;
      if (ev.type == SDL_KEYDOWN) {
        const ViewerAction a = viewer_action_for_key(ev.key.keysym.sym);
        if (a == ViewerAction::Quit) quit = true;
        if (a == ViewerAction::ToggleHelp) help = !help;
        transport.apply(a);
      }
      if (ev.type == SDL_MOUSEBUTTONDOWN && ev.button.button == SDL_BUTTON_LEFT &&
          on_timeline(ev.button.x * ppp, ev.button.y * ppp)) {
        dragging = true;
        seek_to_x(ev.button.x * ppp);
      }
      if (ev.type == SDL_MOUSEMOTION && dragging) seek_to_x(ev.motion.x * ppp);
      if (ev.type == SDL_MOUSEBUTTONUP && ev.button.button == SDL_BUTTON_LEFT) dragging = false;
    }
  }

  // The session to the transport's tick: at once in the stepped mode; else for up to 30 ms a
  // frame, so that a long seek back keeps the window responsive (the HUD says SEEKING meanwhile).
  bool catch_up() {
    if (opt.ticks_per_frame > 0) return player.seek(transport.tick());
    const auto until = Clock::now() + std::chrono::milliseconds(30);
    while (!player.seek(transport.tick(), 2000))
      if (Clock::now() >= until) return false;
    return true;
  }

  std::string status(bool there) const {
    if (!there) return "SEEKING";
    if (transport.paused()) return transport.tick() == transport.last() ? "END" : "PAUSED";
    return "PLAYING " + speed_text(transport.speed());
  }

  void build_scene(bool there) {
    const Session& s = player.session();
    const ReplayHeader& hd = player.header();
    render::HudContext hc;
    hc.title = "replay  \u00b7  " + std::string(method_name(hd.config.method)) + "  \u00b7  " + hd.config.pathway.name;
    hc.status = status(there);
    scene = render::scene_from(s, s.last(), hc, w, h);
    // The replay's own rows in place of the live loop's rate: its tick and time, the metrics so
    // far and the wrench's components.
    std::vector<render::HudLine> rows;
    const std::uint64_t shown = player.position() < 0 ? 0 : static_cast<std::uint64_t>(player.position());
    const Metrics& m = s.metrics();
    const Wrench& wr = s.last().wrench;
    rows.push_back({"tick", std::to_string(shown) + " / " + std::to_string(transport.last())});
    rows.push_back({"replay time", fmt("%.3f s", static_cast<double>(shown) * dt)});
    for (const render::HudLine& l : scene.hud) {
      if (l.label == "haptic rate") continue;
      rows.push_back(l.label == "time" ? render::HudLine{"run time", l.value} : l);
    }
    rows.push_back({"mean separation", fmt("%.2f mm", m.mean_separation_mm())});
    rows.push_back({"mean power", fmt("%.3f mW", m.mean_power_mW())});
    rows.push_back({"energy absorbed", fmt("%.2f mJ", m.energy_absorbed_mJ)});
    rows.push_back(
        {"force", fmt("(%.2f, ", wr.force.x()) + fmt("%.2f, ", wr.force.y()) + fmt("%.2f) N", wr.force.z())});
    rows.push_back({"torque", fmt("(%.1f, ", wr.torque.x()) + fmt("%.1f, ", wr.torque.y()) +
                                  fmt("%.1f) N\u00b7mm", wr.torque.z())});
    rows.push_back({"hash checks", player.mismatches() == 0 ? std::to_string(player.hash_checks()) + " match"
                                                            : std::to_string(player.mismatches()) + " of " +
                                                                  std::to_string(player.hash_checks()) + " differ"});
    scene.hud = std::move(rows);
    scene.timeline.show = true;
    const double last = static_cast<double>(std::max<std::uint64_t>(transport.last(), 1));
    scene.timeline.fraction = static_cast<double>(shown) / last;
    scene.timeline.target = there ? -1.0 : transport.fraction();
    scene.timeline.text = fmt("%.2f s / ", static_cast<double>(shown) * dt) +
                          fmt("%.2f s", static_cast<double>(transport.last()) * dt) + "  \u00b7  tick " +
                          std::to_string(shown) + "  \u00b7  " + speed_text(transport.speed());
    scene.hint = "Space: pause  \u00b7  Left/Right: 1 s  \u00b7  [ ]: speed  \u00b7  H: help";
    if (help) {
      scene.overlay_title = "Keys";
      scene.overlay = viewer_help_lines();
    }
    for (const render::HudItem& i : renderer.hud_layout(scene))
      if (i.kind == render::HudItem::Kind::Timeline) timeline = i;
  }

  ReplayViewerResult run() {
    const auto t0 = Clock::now();
    auto last = t0;
    while (!quit) {
      if (hook) hook(frames);
      scripted(frames);
      handle_events();
      const auto now = Clock::now();
      const double wall = std::chrono::duration<double>(now - last).count();
      last = now;
      win.drawable_size(&w, &h);
      // The first frame shows the start tick; each one after it plays on.
      if (frames > 0) transport.advance(opt.ticks_per_frame > 0 ? opt.ticks_per_frame * dt : wall);
      build_scene(catch_up());
      renderer.draw(scene);
      ++frames;
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      if ((opt.frames > 0 && frames >= opt.frames) || (opt.seconds > 0 && elapsed >= opt.seconds)) quit = true;
      if (quit && !opt.screenshot.empty()) {
        // The back buffer, before the swap: the frame shown last.
        renderer.read_pixels(w, h, shot);
        render::write_png(opt.screenshot, shot);
      }
      win.swap();
    }
    ReplayViewerResult r;
    r.frames = frames;
    r.tick = player.position() < 0 ? 0 : static_cast<std::uint64_t>(player.position());
    r.paused = transport.paused();
    r.speed = transport.speed();
    r.restarts = player.restarts();
    r.hash_checks = player.hash_checks();
    r.mismatches = player.mismatches();
    r.ticks = player.ticks();
    r.tail_message = player.tail_message();
    return r;
  }
};

ReplayViewer::ReplayViewer(const ReplayViewerOptions& opt) : impl_(std::make_unique<Impl>(opt)) {}
ReplayViewer::~ReplayViewer() = default;

void ReplayViewer::set_frame_hook(std::function<void(long)> hook) { impl_->hook = std::move(hook); }

ReplayViewerResult ReplayViewer::run() { return impl_->run(); }

}  // namespace sh
