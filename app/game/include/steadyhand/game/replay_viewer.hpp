#pragma once
/// `steadyhand replay --window`: a recording played in the game's window, with pause, seek on a
/// timeline, speed and a start tick, as a video player or Foxglove lets one scrub a session. The
/// transport (where the replay stands, whether it plays, how fast) is plain logic, tested without
/// a display; the window re-simulates the recording to the transport's tick (ReplayPlayer).
#include "steadyhand/game/game_settings.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sh {

/// What a key asks of the viewer.
enum class ViewerAction : std::uint8_t {
  None,
  TogglePause,
  Back,         ///< 1 s back
  Forward,      ///< 1 s on
  BackMore,     ///< 10 s back
  ForwardMore,  ///< 10 s on
  TickBack,     ///< one tick back, paused
  TickForward,  ///< one tick on, paused
  Start,        ///< to the first tick
  End,          ///< to the last tick
  Slower,       ///< half the speed
  Faster,       ///< twice the speed
  ToggleHelp,
  Quit,
};

struct ViewerKey {
  int keycode;  ///< an SDL_Keycode (SDLK_*)
  ViewerAction action;
  const char* key_name;  ///< as the help shows it
  const char* description;
};

/// Every binding, in help order (one table for the keys and the help, as the game's input_map).
std::span<const ViewerKey> viewer_keys() noexcept;
/// The action bound to an SDL keycode (None when unbound).
ViewerAction viewer_action_for_key(int keycode) noexcept;
/// The help overlay's lines, one an action: "Space          pause / play".
std::vector<std::string> viewer_help_lines();

/// Where the replay stands and how it moves: a tick index in [0, last], playing or paused, at a
/// speed of 1/16 to 16 times real time. Playing past the last tick stops there, paused.
class ReplayTransport {
 public:
  static constexpr double kMinSpeed = 1.0 / 16.0, kMaxSpeed = 16.0;
  /// `last`: the index of the last tick; `from`: the first tick shown (clamped); `ticks_per_s`:
  /// the recording's rate (1 / dt).
  ReplayTransport(std::uint64_t last, std::uint64_t from, double ticks_per_s, bool paused = false);

  /// Applies a key's action (ToggleHelp and Quit are the window's: no change here).
  void apply(ViewerAction a);
  /// Moves to `tick` (clamped), playing or paused as before.
  void seek(std::uint64_t tick);
  /// Moves to the fraction `f` of the timeline, [0, 1] (clamped): tick round(f * last).
  void seek_fraction(double f);
  /// While playing, moves on by `seconds` of wall time at the speed (a fraction of a tick is kept
  /// for the next call); at the last tick, pauses.
  void advance(double seconds);
  void set_speed(double speed);

  std::uint64_t tick() const noexcept { return tick_; }
  std::uint64_t last() const noexcept { return last_; }
  bool paused() const noexcept { return paused_; }
  double speed() const noexcept { return speed_; }
  /// tick() / last(), 0 for a one-tick recording.
  double fraction() const noexcept;

 private:
  void move_by(double ticks);
  std::uint64_t last_;
  double ticks_per_s_;
  std::uint64_t tick_;
  double carry_ = 0.0;  // the fraction of a tick played but not yet shown
  bool paused_;
  double speed_ = 1.0;
};

/// "1x", "2x", "0.5x", "1/16x".
std::string speed_text(double speed);

struct ReplayViewerOptions {
  std::string file;
  std::uint64_t from = 0;  ///< the first tick shown
  bool paused = false;     ///< start paused
  double speed = 1.0;      ///< [1/16, 16]
  GameSettings settings;   ///< the window's size and MSAA
  /// > 0: each frame plays speed × this many ticks, and a seek completes within its frame
  /// (deterministic frames for tests and screenshots); 0: wall time, a seek spread over frames.
  int ticks_per_frame = 0;
  long frames = 0;         ///< > 0: quit after this many frames
  double seconds = 0.0;    ///< > 0: quit after this much wall time, s
  std::string screenshot;  ///< the last frame's back buffer to this PNG
  /// Keys pressed at given frames, "FRAME:KEY,FRAME:KEY,…" (KEY an SDL key name: Space, Left,
  /// Right, "[", "]", Home, End, …; or click@F, a click at the fraction F of the timeline): a
  /// scripted session for screenshots and tests. InputError for a bad list.
  std::string keys;
};

/// Checks a --keys list (ReplayViewerOptions::keys) without a display: InputError for a bad one.
void check_viewer_keys(const std::string& keys);

/// Where a viewer ended, for the command's last line and the tests.
struct ReplayViewerResult {
  long frames = 0;
  std::uint64_t tick = 0;  ///< the tick shown last
  bool paused = false;
  double speed = 1.0;
  std::uint64_t restarts = 0;  ///< re-simulations from the first tick (seeks back)
  std::uint64_t hash_checks = 0, mismatches = 0;
  std::uint64_t ticks = 0;   ///< the ticks the file holds (its valid part)
  std::string tail_message;  ///< "" for a complete file, else the reader's line (replays/reader.hpp)
};

class ReplayViewer {
 public:
  /// Opens the recording (InputError as ReplayPlayer) and the window (std::runtime_error without a
  /// display or GL 3.3).
  explicit ReplayViewer(const ReplayViewerOptions& opt);
  ~ReplayViewer();
  ReplayViewer(const ReplayViewer&) = delete;
  ReplayViewer& operator=(const ReplayViewer&) = delete;

  /// Called at the start of every frame with its number (0, 1, …), e.g. to push SDL events.
  void set_frame_hook(std::function<void(long)> hook);
  /// Plays until quit (Esc, Q, the window closed), --frames or --seconds.
  ReplayViewerResult run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sh
