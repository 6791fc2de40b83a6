#include "steadyhand/game/game_settings.hpp"

#include "steadyhand/engine/assets.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sh {

namespace {

// A setter checks the node's type and range and stores it; it returns "" or the problem.
using Setter = std::function<std::string(GameSettings&, const toml::node&)>;

struct Field {
  const char* table;
  const char* key;
  Setter set;
};

Setter number(double GameSettings::*m, double lo, double hi, bool hi_open, const char* unit) {
  return [=](GameSettings& g, const toml::node& n) -> std::string {
    const std::optional<double> d = n.value<double>();
    if (!(n.is_floating_point() || n.is_integer()) || !d) return std::string("must be a number (") + unit + ")";
    if (!std::isfinite(*d) || *d < lo || (hi_open ? *d >= hi : *d > hi))
      return "must be in [" + format_double(lo) + ", " + format_double(hi) + (hi_open ? ")" : "]") + " (" + unit +
             "), not " + format_double(*d);
    g.*m = *d;
    return "";
  };
}

Setter integer(int GameSettings::*m, std::int64_t lo, std::int64_t hi) {
  return [=](GameSettings& g, const toml::node& n) -> std::string {
    const std::optional<std::int64_t> v = n.value<std::int64_t>();
    if (!n.is_integer() || !v) return "must be an integer";
    if (*v < lo || *v > hi) return "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", not " + std::to_string(*v);
    g.*m = static_cast<int>(*v);
    return "";
  };
}

Setter boolean(bool GameSettings::*m) {
  return [=](GameSettings& g, const toml::node& n) -> std::string {
    if (!n.is_boolean()) return "must be true or false";
    g.*m = *n.value<bool>();
    return "";
  };
}

Setter string(std::string GameSettings::*m, std::function<std::string(const std::string&)> check = {}) {
  return [=](GameSettings& g, const toml::node& n) -> std::string {
    if (!n.is_string()) return "must be a string";
    std::string v = *n.value<std::string>();
    if (check)
      if (std::string e = check(v); !e.empty()) return e;
    g.*m = std::move(v);
    return "";
  };
}

// A member of a mapping struct, checked by the mapping's own validate() after the change.
template <class Mapping>
Setter mapping(Mapping GameSettings::*map, double Mapping::*m, const char* unit) {
  return [=](GameSettings& g, const toml::node& n) -> std::string {
    const std::optional<double> d = n.value<double>();
    if (!(n.is_floating_point() || n.is_integer()) || !d) return std::string("must be a number (") + unit + ")";
    Mapping trial = g.*map;
    trial.*m = *d;
    try {
      validate(trial);
    } catch (const InputError& e) {
      return e.what();
    }
    g.*map = trial;
    return "";
  };
}

std::string check_device(const std::string& v) {
  try {
    find_device(v);
  } catch (const InputError&) {
    return "unknown device '" + v + "' (expected one of " + device_names() + ")";
  }
  return "";
}

std::string check_method(const std::string& v) {
  if (parse_method(v)) return "";
  return "unknown method '" + v + "' (expected one of " + std::string(method_list()) + ")";
}

std::string check_nonempty(const std::string& v) { return v.empty() ? "must not be empty" : ""; }

const std::vector<Field>& fields() {
  using G = GameSettings;
  static const std::vector<Field> f = {
      {"window", "width", integer(&G::width, 16, 8192)},
      {"window", "height", integer(&G::height, 16, 8192)},
      {"window", "samples", integer(&G::samples, 0, 16)},
      {"game", "device", string(&G::device, check_device)},
      {"game", "pathway", string(&G::pathway, check_nonempty)},
      {"game", "method", string(&G::method, check_method)},
      {"game", "blind", boolean(&G::blind)},
      {"game", "countdown_s", number(&G::countdown_s, 0.0, 3600.0, false, "s")},
      {"game", "seed",
       [](G& g, const toml::node& n) -> std::string {
         const std::optional<std::int64_t> v = n.value<std::int64_t>();
         if (!n.is_integer() || !v || *v < 0) return "must be an integer >= 0";
         g.seed = static_cast<std::uint64_t>(*v);
         return "";
       }},
      {"game", "participant", integer(&G::participant, 0, 1'000'000)},
      {"game", "w5d_address", string(&G::w5d_address)},
      {"record", "enabled", boolean(&G::record)},
      {"record", "dir", string(&G::record_dir)},
      {"mouse", "mm_per_px", mapping(&G::mouse, &MouseMapping::mm_per_px, "mm/px")},
      {"mouse", "wheel_mm", mapping(&G::mouse, &MouseMapping::wheel_mm, "mm")},
      {"mouse", "rad_per_px", mapping(&G::mouse, &MouseMapping::rad_per_px, "rad/px")},
      {"mouse", "nudge_mm", mapping(&G::mouse, &MouseMapping::nudge_mm, "mm")},
      {"mouse", "depth_step_mm", mapping(&G::mouse, &MouseMapping::depth_step_mm, "mm")},
      {"gamepad", "dead_zone", mapping(&G::gamepad, &GamepadMapping::dead_zone, "fraction")},
      {"gamepad", "exponent", mapping(&G::gamepad, &GamepadMapping::exponent, "")},
      {"gamepad", "max_speed_mm_s", mapping(&G::gamepad, &GamepadMapping::max_speed_mm_s, "mm/s")},
      {"gamepad", "max_depth_speed_mm_s", mapping(&G::gamepad, &GamepadMapping::max_depth_speed_mm_s, "mm/s")},
      {"gamepad", "max_tilt_rate_rad_s", mapping(&G::gamepad, &GamepadMapping::max_tilt_rate_rad_s, "rad/s")},
      {"gamepad", "max_dt_s", mapping(&G::gamepad, &GamepadMapping::max_dt_s, "s")},
      {"audio", "enabled", boolean(&G::audio_enabled)},
      {"audio", "volume", number(&G::audio_volume, 0.0, 1.0, false, "fraction of full volume")},
      {"haptic", "spin_us", number(&G::haptic_spin_us, 0.0, 1000.0, true, "us")},
      {"haptic", "fifo", boolean(&G::haptic_fifo)},
      {"haptic", "priority", integer(&G::haptic_priority, 1, 99)},
      {"haptic", "lock_memory", boolean(&G::haptic_lock_memory)},
  };
  return f;
}

std::string where(const std::string& name, const toml::source_region& r) {
  return name + ":" + std::to_string(r.begin.line);
}

std::string known_keys(const std::string& table) {
  std::string s;
  for (const Field& f : fields())
    if (table == f.table) s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

}  // namespace

GameSettings parse_game_settings(const std::string& text, const std::string& name, GameSettings g) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (auto&& [tkey, tnode] : root) {
    const std::string table(tkey.str());
    if (known_keys(table).empty())
      throw InputError(where(name, tnode.source()) + ": unknown table '" + table +
                       "' (expected window, game, record, mouse, gamepad, audio, haptic)");
    const toml::table* t = tnode.as_table();
    if (!t) throw InputError(where(name, tnode.source()) + ": '" + table + "' must be a table");
    for (auto&& [k, v] : *t) {
      const std::string key(k.str());
      const Field* f = nullptr;
      for (const Field& c : fields())
        if (table == c.table && key == c.key) f = &c;
      if (!f)
        throw InputError(where(name, v.source()) + ": unknown key " + table + "." + key + " (known: " +
                         known_keys(table) + ")");
      if (std::string e = f->set(g, v); !e.empty()) throw InputError(where(name, v.source()) + ": " + table + "." + key + " " + e);
    }
  }
  return g;
}

GameSettings load_game_settings(const std::string& path, GameSettings base) {
  return parse_game_settings(read_text_file(path, kMaxSettingsFileBytes, "the settings file"), path, std::move(base));
}

std::string default_settings_path(const std::string& assets) { return assets_dir(assets) + "/game.toml"; }

std::string default_record_dir() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg && xdg[0] == '/') return std::string(xdg) + "/steadyhand/recordings";
  const char* home = std::getenv("HOME");
  if (home && home[0] == '/') return std::string(home) + "/.local/share/steadyhand/recordings";
  return "recordings";
}

std::string resolve_record_dir(const std::string& dir) {
  if (dir.empty()) return default_record_dir();
  if (dir.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    if (home && home[0]) return std::string(home) + dir.substr(1);
  }
  return dir;
}

}  // namespace sh
