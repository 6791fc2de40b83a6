#include "steadyhand/game/game_settings.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/toml_parse.hpp"
#include "steadyhand/devices/device_factory.hpp"
#include "steadyhand/engine/assets.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace sh {

namespace {

// A setter checks a value's type and range and stores it; it throws InputError with the problem
// alone ("must be in [0, 3600] (s), not 4000"), and the caller says where the value came from.
using Setter = std::function<void(GameSettings&, const SettingValue&)>;

struct Field {
  const char* table;
  const char* key;
  Setter set;
};

// A TOML integer is a number too; a boolean, a string or nothing is not.
std::optional<double> as_number(const SettingValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::nullopt;
}

Setter number(double GameSettings::*m, double lo, double hi, bool hi_open, const char* unit) {
  return [=](GameSettings& g, const SettingValue& v) {
    const std::optional<double> d = as_number(v);
    if (!d) throw InputError(std::string("must be a number (") + unit + ")");
    if (!std::isfinite(*d) || *d < lo || (hi_open ? *d >= hi : *d > hi))
      throw InputError("must be in [" + format_double(lo) + ", " + format_double(hi) + (hi_open ? ")" : "]") + " (" +
                       unit + "), not " + format_double(*d));
    g.*m = *d;
  };
}

Setter integer(int GameSettings::*m, std::int64_t lo, std::int64_t hi) {
  return [=](GameSettings& g, const SettingValue& v) {
    const auto* i = std::get_if<std::int64_t>(&v);
    if (!i) throw InputError("must be an integer");
    if (*i < lo || *i > hi)
      throw InputError("must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", not " + std::to_string(*i));
    g.*m = static_cast<int>(*i);
  };
}

Setter boolean(bool GameSettings::*m) {
  return [=](GameSettings& g, const SettingValue& v) {
    const auto* b = std::get_if<bool>(&v);
    if (!b) throw InputError("must be true or false");
    g.*m = *b;
  };
}

Setter string(std::string GameSettings::*m, void (*check)(const std::string&) = nullptr) {
  return [=](GameSettings& g, const SettingValue& v) {
    const auto* s = std::get_if<std::string>(&v);
    if (!s) throw InputError("must be a string");
    if (check) check(*s);
    g.*m = *s;
  };
}

// A member of a mapping struct, checked by the mapping's own validate() after the change.
template <class Mapping>
Setter mapping(Mapping GameSettings::*map, double Mapping::*m, const char* unit) {
  return [=](GameSettings& g, const SettingValue& v) {
    const std::optional<double> d = as_number(v);
    if (!d) throw InputError(std::string("must be a number (") + unit + ")");
    Mapping trial = g.*map;
    trial.*m = *d;
    validate(trial);  // InputError with the problem alone
    g.*map = trial;
  };
}

void check_device(const std::string& v) {
  try {
    find_device(v);
  } catch (const InputError&) {
    throw InputError("unknown device '" + v + "' (expected one of " + device_names() + ")");
  }
}

void check_method(const std::string& v) {
  if (!parse_method(v))
    throw InputError("unknown method '" + v + "' (expected one of " + std::string(method_list()) + ")");
}

void check_nonempty(const std::string& v) {
  if (v.empty()) throw InputError("must not be empty");
}

const std::vector<Field>& fields() {
  using G = GameSettings;
  // The one range of each setting, whether it comes from game.toml or from a command-line option.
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
       [](G& g, const SettingValue& v) {
         const auto* i = std::get_if<std::int64_t>(&v);
         if (!i || *i < 0) throw InputError("must be an integer >= 0");
         g.seed = static_cast<std::uint64_t>(*i);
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

const Field* find_field(std::string_view table, std::string_view key) {
  for (const Field& f : fields())
    if (table == f.table && key == f.key) return &f;
  return nullptr;
}

// The value of a TOML node as the setters take it; an array, a table or a date is none of them.
SettingValue value_of(const toml::node& n) {
  if (const auto* b = n.as_boolean()) return b->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* d = n.as_floating_point()) return d->get();
  if (const auto* s = n.as_string()) return s->get();
  return std::monostate{};
}

std::string known_keys(const std::string& table) {
  std::string s;
  for (const Field& f : fields())
    if (table == f.table) s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

}  // namespace

GameSettings parse_game_settings(const std::string& text, const std::string& name, GameSettings g) {
  const toml::table root = parse_toml(text, name);
  for (auto&& [tkey, tnode] : root) {
    const std::string table(tkey.str());
    if (known_keys(table).empty())
      throw InputError(where(name, tnode.source()) + ": unknown table '" + table +
                       "' (expected window, game, record, mouse, gamepad, audio, haptic)");
    const toml::table* t = tnode.as_table();
    if (!t) throw InputError(where(name, tnode.source()) + ": '" + table + "' must be a table");
    for (auto&& [k, v] : *t) {
      const std::string key(k.str());
      const Field* f = find_field(table, key);
      if (!f)
        throw InputError(where(name, v.source()) + ": unknown key " + table + "." + key +
                         " (known: " + known_keys(table) + ")");
      try {
        f->set(g, value_of(v));
      } catch (const InputError& e) {
        throw InputError(where(name, v.source()) + ": " + table + "." + key + " " + e.what());
      }
    }
  }
  return g;
}

void set_game_setting(GameSettings& g, std::string_view key, const SettingValue& v) {
  const std::size_t dot = key.find('.');
  const Field* f = dot == std::string_view::npos ? nullptr : find_field(key.substr(0, dot), key.substr(dot + 1));
  SH_DEMAND(f != nullptr, "no setting " + std::string(key));  // the keys are the program's
  f->set(g, v);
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
