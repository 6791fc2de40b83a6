#pragma once
/// The game's settings (`steadyhand play --settings FILE`, default assets/game.toml, where every
/// key is listed with its default). Tables and keys:
///
///   [window]  width, height (pixels, 16..8192), samples (MSAA 0..16; 0 = auto)
///   [game]    device (a --device name), pathway ("1".."6" or a pathway .toml file), method (UC,
///             DFC3T, DFC3R, FC6, DFC6, DFC6C), blind (bool), countdown_s (s, [0, 3600]), seed (>= 0),
///             participant (scripted participant index, 0..1000000), w5d_address ("" = discover)
///   [record]  enabled (bool), dir ("" = $XDG_DATA_HOME/steadyhand/recordings, else
///             ~/.local/share/steadyhand/recordings; a leading "~/" is the home folder)
///   [mouse]   mm_per_px, wheel_mm, rad_per_px, nudge_mm, depth_step_mm (MouseMapping)
///   [gamepad] dead_zone, exponent, max_speed_mm_s, max_depth_speed_mm_s, max_tilt_rate_rad_s,
///             max_dt_s (GamepadMapping)
///   [audio]   enabled (bool), volume ([0, 1])
///   [haptic]  spin_us ([0, 1000) µs), fifo (bool), priority (1..99), lock_memory (bool)
///
/// A key left out keeps its default. An unknown table or key, a value of the wrong type or out
/// of range is an InputError "FILE:LINE: …" naming the key. A command-line option that overrides
/// a setting goes through the same table (set_game_setting), so it has the same range and message.
#include "steadyhand/devices/gamepad_device.hpp"
#include "steadyhand/devices/mouse_device.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

namespace sh {

struct GameSettings {
  // [window]
  int width = 1280;  ///< pixels
  int height = 720;  ///< pixels
  int samples = 0;   ///< MSAA samples; 0: auto (4 on a GPU, 1 on a software rasteriser)
  // [game]
  std::string device = "mouse";  ///< the input device of the window game (the headless demo is always scripted)
  std::string pathway = "1";
  std::string method = "DFC6";
  bool blind = false;
  double countdown_s = 3.0;  ///< s
  std::uint64_t seed = 1;
  int participant = 0;      ///< device "scripted": index into the default population
  std::string w5d_address;  ///< device "w5d": a.b.c.d[:port]; empty: discover by broadcast
  // [record]
  bool record = true;      ///< record every run
  std::string record_dir;  ///< empty: default_record_dir()
  // [mouse], [gamepad]
  MouseMapping mouse;
  GamepadMapping gamepad;
  // [audio] (read and validated; used by the sound of the game)
  bool audio_enabled = true;
  double audio_volume = 0.5;  ///< [0, 1]
  // [haptic]
  double haptic_spin_us = 500.0;   ///< busy-wait before each deadline, µs, [0, 1000)
  bool haptic_fifo = true;         ///< ask for SCHED_FIFO
  int haptic_priority = 80;        ///< 1..99
  bool haptic_lock_memory = true;  ///< ask for mlockall
};

/// A setting's value as given, in game.toml or on the command line, before its check.
using SettingValue = std::variant<std::monostate, bool, std::int64_t, double, std::string>;

/// Sets `key` ("table.key", e.g. "game.countdown_s") of `g` to `v` through the settings table:
/// the one type and range check of that setting. Throws InputError with the problem alone (e.g.
/// "must be in [0, 3600] (s), not 4000"); the caller says where the value came from. A key that is
/// not in the table is a programming error (ProgramError).
void set_game_setting(GameSettings& g, std::string_view key, const SettingValue& v);

/// Parses settings TOML `text` (named `name` in messages) over `base`. Throws InputError
/// "NAME:LINE: …" for a syntax error, an unknown table or key, or a bad value.
GameSettings parse_game_settings(const std::string& text, const std::string& name, GameSettings base = {});

/// Reads and parses the file; InputError when it cannot be read.
GameSettings load_game_settings(const std::string& path, GameSettings base = {});

/// The bundled settings file: <assets>/game.toml (assets_dir(assets)).
std::string default_settings_path(const std::string& assets = "");

/// Where recordings go when [record] dir is empty: $XDG_DATA_HOME/steadyhand/recordings when
/// XDG_DATA_HOME is set (and absolute), else $HOME/.local/share/steadyhand/recordings, else
/// ./recordings.
std::string default_record_dir();

/// `dir` with a leading "~/" replaced by $HOME/, and "" by default_record_dir().
std::string resolve_record_dir(const std::string& dir);

}  // namespace sh
