#include "steadyhand/sweep/plan.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/fnv1a.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/toml_parse.hpp"
#include "steadyhand/constraints/params.hpp"
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/sim_handle.hpp"
#include "steadyhand/study/study_files.hpp"
#include "steadyhand/study/study_run.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

namespace sh {

namespace {

namespace fs = std::filesystem;

// What one level of the plan ([study], a grid, an axis value) sets of a cell's study; unset keys
// come from the level below.
struct Settings {
  std::optional<int> participants, pathways;
  std::optional<std::uint64_t> seed;
  std::optional<std::vector<Method>> methods;
  std::optional<double> speed, theta, arm_stiffness;
  std::optional<std::string> population;  // absolute, "" for the built-in one
  std::optional<WalkReading> walk;
};

// The study keys a level may set, in the order a cell's name would list them.
constexpr const char* kStudyKeys[] = {"participants", "pathways",      "seed",       "methods", "deformation_speed",
                                      "theta",        "arm_stiffness", "population", "walk"};

bool is_study_key(std::string_view k) {
  for (const char* s : kStudyKeys)
    if (k == s) return true;
  return false;
}

// The plan's reader: every error names the file, the line and the key.
class Reader {
 public:
  Reader(std::string file, fs::path folder) : file_(std::move(file)), folder_(std::move(folder)) {}

  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& problem) const {
    const std::uint64_t line = n.source().begin.line > 0 ? n.source().begin.line : 1;
    throw InputError::at_line(file_, line, key + ": " + problem);
  }

  std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi) const {
    if (!n.is_integer()) fail(n, key, "must be an integer");
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < lo || v > hi)
      fail(n, key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", not " + std::to_string(v));
    return v;
  }

  double number(const toml::node& n, const std::string& key, double lo, double hi, const char* unit) const {
    if (!n.is_integer() && !n.is_floating_point()) fail(n, key, std::string("must be a number (") + unit + ")");
    const double v = *n.value<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n, key,
           "must be in [" + format_double(lo) + ", " + format_double(hi) + "] (" + unit + "), not " + format_double(v));
    return v;
  }

  std::string string(const toml::node& n, const std::string& key) const {
    if (!n.is_string()) fail(n, key, "must be a string");
    return *n.value<std::string>();
  }

  // One study key's value into `s`; `key` as the messages name it (its table's path before it).
  void study_value(const std::string& name, const std::string& key, const toml::node& n, Settings& s) {
    if (name == "participants") {
      s.participants = static_cast<int>(integer(n, key, 1, kMaxStudyParticipants));
    } else if (name == "pathways") {
      s.pathways = static_cast<int>(integer(n, key, 1, kBuiltinPathwayCount));
    } else if (name == "seed") {
      s.seed = static_cast<std::uint64_t>(integer(n, key, 0, INT64_MAX));
    } else if (name == "methods") {
      const toml::array* a = n.as_array();
      if (!a || a->empty()) fail(n, key, "must be a non-empty array of method names, e.g. [\"UC\", \"DFC6\"]");
      std::vector<std::string> names;
      for (const toml::node& m : *a) names.push_back(string(m, key));
      try {
        s.methods = parse_study_methods(names);
      } catch (const InputError& e) {
        fail(n, key, e.what());
      }
    } else if (name == "deformation_speed") {
      s.speed = number(n, key, 0.0, kMaxDeformationSpeedMmS, "mm/s");
    } else if (name == "theta") {
      DfcParams p;
      p.theta = number(n, key, 0.0, 1.5707963267948966, "rad");
      if (MaybeProblem e = validation_error(p)) fail(n, key, e->message);
      s.theta = p.theta;
    } else if (name == "arm_stiffness") {
      HandleSettings h;
      h.coupling_N_mm = number(n, key, 0.0, 1e6, "N/mm");
      try {
        validate(h);
      } catch (const InputError& e) {
        fail(n, key, e.what());
      }
      s.arm_stiffness = h.coupling_N_mm;
    } else if (name == "population") {
      const std::string p = string(n, key);
      if (p.empty()) {
        s.population = "";
        return;
      }
      std::error_code ec;
      const fs::path abs = fs::weakly_canonical(folder_ / p, ec);
      if (ec || !fs::is_regular_file(abs, ec))
        fail(n, key, "'" + p + "' is not a file (relative to the plan's folder)");
      population(n, key, abs.string());
      s.population = abs.string();
    } else if (name == "walk") {
      const std::string w = string(n, key);
      const std::optional<WalkReading> r = parse_walk_reading(w);
      if (!r)
        fail(n, key,
             "'" + w +
                 "': expected persistent:TURN_RATE (rad/sqrt(s)) or memoryless:UPDATE_HZ (Hz), e.g. "
                 "memoryless:40");
      s.walk = r;
    }
  }

  // A population file, read and checked once: its text for the cell and the plan's hash.
  const std::string& population(const toml::node& n, const std::string& key, const std::string& path) {
    auto it = populations_.find(path);
    if (it != populations_.end()) return it->second;
    try {
      const ParticipantPopulation pop = load_participant_population(path);
      return populations_.emplace(path, participant_population_toml(pop)).first->second;
    } catch (const InputError& e) {
      fail(n, key, e.what());
    }
  }
  const std::map<std::string, std::string>& populations() const { return populations_; }

  // A table's study keys into `s`; any other key than `allowed` is an error.
  Settings settings(const toml::table& t, const std::string& where, const std::set<std::string>& allowed) {
    Settings s;
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (allowed.count(key)) continue;
      if (!is_study_key(key))
        fail(v, where + key,
             "unknown key (a study key: participants, pathways, seed, methods, deformation_speed, "
             "theta, arm_stiffness, population, walk)");
      study_value(key, where + key, v, s);
    }
    return s;
  }

 private:
  std::string file_;
  fs::path folder_;
  std::map<std::string, std::string> populations_;
};

// One value of an axis: the label it gives a cell's name and what it sets.
struct AxisValue {
  std::string label;
  Settings set;
  std::set<std::string> keys;  // the study keys it sets
};

struct Axis {
  std::string name;
  std::vector<AxisValue> values;
};

// A label as a folder name takes it: letters, digits and . _ + -, anything else as '-'.
std::string plain_label(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-')) c = '-';
  return s;
}

bool plain_name(const std::string& s) {
  if (s.empty() || s.size() > 64 || s.front() == '.' || s.front() == '-') return false;
  return plain_label(s) == s;
}

// The label of a plain (one-key) axis value.
std::string value_label(const std::string& key, const toml::node& n, const Settings& s) {
  if (key == "methods") {
    std::string l;
    for (Method m : *s.methods) l += (l.empty() ? "" : "+") + std::string(method_name(m));
    return l;
  }
  if (key == "population")
    return s.population->empty() ? std::string("builtin") : plain_label(fs::path(*s.population).stem().string());
  if (key == "walk") return plain_label(walk_reading_name(*s.walk));
  if (n.is_integer()) return std::to_string(*n.value<std::int64_t>());
  return plain_label(format_double(*n.value<double>()));
}

Axis read_axis(Reader& r, const std::string& where, const std::string& name, const toml::node& n) {
  Axis a{name, {}};
  const std::string key = where + name;
  if (!is_study_key(name)) {
    // A compound axis: each value a table of study keys with its label.
    if (!plain_name(name)) r.fail(n, key, "an axis name is letters, digits, _ or - (at most 64)");
    const toml::array* arr = n.as_array();
    if (!arr || arr->empty())
      r.fail(n, key,
             "must be a non-empty array of tables, each with a label and study keys, e.g. [{ label = \"a\", "
             "walk = \"persistent:20\" }] (or name a study key: participants, pathways, seed, methods, "
             "deformation_speed, theta, arm_stiffness, population, walk)");
    for (const toml::node& v : *arr) {
      const toml::table* t = v.as_table();
      if (!t) r.fail(v, key, "each value must be a table with a label and study keys");
      const toml::node* label = t->get("label");
      if (!label) r.fail(v, key, "a value has no label");
      AxisValue av{r.string(*label, key + ".label"), r.settings(*t, key + ".", {"label"}), {}};
      if (!plain_name(av.label)) r.fail(*label, key + ".label", "is letters, digits, . _ + or - (at most 64)");
      for (const auto& [k, _] : *t)
        if (k.str() != "label") av.keys.insert(std::string(k.str()));
      if (av.keys.empty()) r.fail(v, key, "the value '" + av.label + "' sets no study key");
      a.values.push_back(std::move(av));
    }
    return a;
  }
  // The seed axis may be a range: { from = 1, count = 100 }.
  if (name == "seed" && n.is_table()) {
    const toml::table& t = *n.as_table();
    for (const auto& [k, v] : t)
      if (k.str() != "from" && k.str() != "count") r.fail(v, key + "." + std::string(k.str()), "unknown key");
    const toml::node* from = t.get("from");
    const toml::node* count = t.get("count");
    if (!from || !count) r.fail(n, key, "a range is { from = FIRST, count = N }");
    const std::int64_t f = r.integer(*from, key + ".from", 0, INT64_MAX / 2);
    const std::int64_t c = r.integer(*count, key + ".count", 1, static_cast<std::int64_t>(kMaxSweepCells));
    for (std::int64_t i = 0; i < c; ++i) {
      Settings s;
      s.seed = static_cast<std::uint64_t>(f + i);
      a.values.push_back({std::to_string(f + i), s, {"seed"}});
    }
    return a;
  }
  const toml::array* arr = n.as_array();
  if (!arr || arr->empty()) r.fail(n, key, "an axis must be a non-empty array of values");
  for (const toml::node& v : *arr) {
    Settings s;
    r.study_value(name, key, v, s);
    a.values.push_back({value_label(name, v, s), s, {name}});
  }
  return a;
}

std::vector<Axis> read_axes(Reader& r, const toml::node* n, const std::string& where) {
  std::vector<Axis> axes;
  if (!n) return axes;
  const toml::table* t = n->as_table();
  if (!t) r.fail(*n, where, "must be a table of axes");
  // In the plan's order (toml++ keeps a table's keys sorted): the last axis varies fastest.
  std::vector<std::pair<std::string, const toml::node*>> keys;
  for (const auto& [k, v] : *t) keys.emplace_back(std::string(k.str()), &v);
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    const toml::source_position pa = a.second->source().begin, pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  for (const auto& [k, v] : keys) axes.push_back(read_axis(r, where + ".", k, *v));
  return axes;
}

void overlay(Settings& to, const Settings& from) {
  if (from.participants) to.participants = from.participants;
  if (from.pathways) to.pathways = from.pathways;
  if (from.seed) to.seed = from.seed;
  if (from.methods) to.methods = from.methods;
  if (from.speed) to.speed = from.speed;
  if (from.theta) to.theta = from.theta;
  if (from.arm_stiffness) to.arm_stiffness = from.arm_stiffness;
  if (from.population) to.population = from.population;
  if (from.walk) to.walk = from.walk;
}

std::vector<int> power_sizes(Reader& r, const toml::node& n) {
  std::vector<int> sizes;
  const std::string key = "power.participants";
  if (const toml::table* t = n.as_table()) {
    for (const auto& [k, v] : *t)
      if (k.str() != "from" && k.str() != "to" && k.str() != "step")
        r.fail(v, key + "." + std::string(k.str()), "unknown key");
    const toml::node *from = t->get("from"), *to = t->get("to"), *step = t->get("step");
    if (!from || !to) r.fail(n, key, "a range is { from = 2, to = 30, step = 2 }");
    const auto f = r.integer(*from, key + ".from", 2, kMaxStudyParticipants);
    const auto e = r.integer(*to, key + ".to", f, kMaxStudyParticipants);
    const auto s = step ? r.integer(*step, key + ".step", 1, kMaxStudyParticipants) : 1;
    for (auto i = f; i <= e; i += s) sizes.push_back(static_cast<int>(i));
    return sizes;
  }
  const toml::array* a = n.as_array();
  if (!a || a->empty()) r.fail(n, key, "must be an array of participant counts or { from, to, step }");
  for (const toml::node& v : *a) {
    const int i = static_cast<int>(r.integer(v, key, 2, kMaxStudyParticipants));
    if (!sizes.empty() && i <= sizes.back()) r.fail(v, key, "must be ascending, each given once");
    sizes.push_back(i);
  }
  return sizes;
}

}  // namespace

std::uint64_t SweepPlan::runs() const noexcept {
  std::uint64_t n = 0;
  for (const SweepCell& c : cells) n += c.runs;
  return n;
}

SweepPlan parse_sweep_plan(const std::string& text, const std::string& file) {
  const toml::table root = parse_toml(text, file, "syntax: ");
  Reader r(file, fs::absolute(fs::path(file)).parent_path());
  SweepPlan plan;
  plan.file = file;
  for (const auto& [k, v] : root) {
    const std::string_view key = k.str();
    if (key != "sweep" && key != "study" && key != "axes" && key != "grid" && key != "power")
      r.fail(v, std::string(key), "unknown table (expected [sweep], [study], [axes], [[grid]] or [power])");
    if (key != "grid" && !v.is_table()) r.fail(v, std::string(key), "must be a table");
  }
  const toml::table* sweep = root["sweep"].as_table();
  if (!sweep) throw InputError::at_line(file, 1, "sweep: missing table [sweep] (with name = \"...\")");
  for (const auto& [k, v] : *sweep)
    if (k.str() != "name" && k.str() != "kind" && k.str() != "description")
      r.fail(v, "sweep." + std::string(k.str()), "unknown key (expected name, kind, description)");
  if (const toml::node* n = sweep->get("description")) r.string(*n, "sweep.description");
  const toml::node* name = sweep->get("name");
  if (!name) r.fail(*sweep, "sweep.name", "missing");
  plan.name = r.string(*name, "sweep.name");
  if (!plain_name(plan.name)) r.fail(*name, "sweep.name", "is letters, digits, . _ + or - (at most 64)");
  if (const toml::node* kind = sweep->get("kind")) {
    const std::string k = r.string(*kind, "sweep.kind");
    if (k == "power")
      plan.kind = SweepKind::Power;
    else if (k != "study")
      r.fail(*kind, "sweep.kind", "'" + k + "': expected study or power");
  }

  Settings base;
  if (const toml::table* study = root["study"].as_table()) base = r.settings(*study, "study.", {});
  const std::vector<Axis> global = read_axes(r, root.get("axes"), "axes");

  const toml::node* grids = root.get("grid");
  if (!grids) throw InputError::at_line(file, 1, "grid: no [[grid]]: a plan has at least one");
  const toml::array* garr = grids->as_array();
  if (!garr || garr->empty()) r.fail(*grids, "grid", "must be an array of tables ([[grid]])");

  std::set<std::string> names;
  for (const toml::node& gn : *garr) {
    const toml::table* g = gn.as_table();
    if (!g) r.fail(gn, "grid", "each [[grid]] must be a table");
    const toml::node* gname = g->get("name");
    if (!gname) r.fail(gn, "grid.name", "missing");
    const std::string grid = r.string(*gname, "grid.name");
    if (!plain_name(grid)) r.fail(*gname, "grid.name", "is letters, digits, . _ + or - (at most 64)");
    Settings fixed = base;
    const Settings own = r.settings(*g, "grid.", {"name", "axes"});
    overlay(fixed, own);
    std::set<std::string> own_keys;
    for (const auto& [k, _] : *g)
      if (is_study_key(k.str())) own_keys.insert(std::string(k.str()));
    std::vector<Axis> axes = global;
    for (Axis& a : read_axes(r, g->get("axes"), "grid.axes")) axes.push_back(std::move(a));
    // No study key set twice in one grid: by the grid and an axis, or by two axes.
    std::set<std::string> axis_names, set_by_axes;
    for (const Axis& a : axes) {
      if (!axis_names.insert(a.name).second)
        r.fail(gn, "grid '" + grid + "'.axes." + a.name, "given twice (in [axes] and the grid's axes?)");
      std::set<std::string> keys;
      for (const AxisValue& v : a.values) keys.insert(v.keys.begin(), v.keys.end());
      for (const std::string& k : keys) {
        if (own_keys.count(k))
          r.fail(gn, "grid '" + grid + "'." + k, "set by the grid and by the axis '" + a.name + "'");
        if (!set_by_axes.insert(k).second)
          r.fail(gn, "grid '" + grid + "'." + k, "set by two axes (one of them '" + a.name + "')");
      }
      if (std::find(plan.axes.begin(), plan.axes.end(), a.name) == plan.axes.end()) plan.axes.push_back(a.name);
    }
    // The product of the axes, the last fastest.
    std::uint64_t count = 1;
    for (const Axis& a : axes) {
      count *= a.values.size();
      if (count > kMaxSweepCells)
        r.fail(gn, "grid '" + grid + "'", "more than " + std::to_string(kMaxSweepCells) + " cells");
    }
    std::vector<std::size_t> at(axes.size(), 0);
    for (std::uint64_t c = 0; c < count; ++c) {
      Settings s = fixed;
      SweepCell cell;
      cell.grid = grid;
      cell.name = grid;
      for (std::size_t i = 0; i < axes.size(); ++i) {
        const AxisValue& v = axes[i].values[at[i]];
        overlay(s, v.set);
        cell.axes.emplace_back(axes[i].name, v.label);
        cell.name += "." + axes[i].name + "=" + v.label;
      }
      for (std::size_t i = axes.size(); i-- > 0;) {
        if (++at[i] < axes[i].values.size()) break;
        at[i] = 0;
      }
      StudyOptions& o = cell.study;
      if (s.participants) o.participants = *s.participants;
      if (s.pathways) o.pathways = *s.pathways;
      if (s.seed) o.seed = *s.seed;
      if (s.methods) o.methods = *s.methods;
      if (s.speed) o.deformation_speed_mm_s = *s.speed;
      o.theta = s.theta;
      o.arm_stiffness_N_mm = s.arm_stiffness;
      o.walk = s.walk;
      o.jobs = 0;
      cell.population_file = s.population.value_or("");
      cell.population_toml = cell.population_file.empty() ? participant_population_toml(ParticipantPopulation{})
                                                          : r.populations().at(cell.population_file);
      cell.runs =
          static_cast<std::uint64_t>(o.participants) * static_cast<std::uint64_t>(o.pathways) * o.methods.size();
      if (cell.name.size() > 200) r.fail(gn, "grid '" + grid + "'", "the cell name '" + cell.name + "' is too long");
      if (!names.insert(cell.name).second)
        r.fail(gn, "grid '" + grid + "'",
               "two cells named '" + cell.name + "' (two grids of one name, or labels alike?)");
      plan.cells.push_back(std::move(cell));
      if (plan.cells.size() > kMaxSweepCells)
        r.fail(gn, "grid '" + grid + "'", "the plan has more than " + std::to_string(kMaxSweepCells) + " cells");
    }
  }
  if (plan.runs() > kMaxSweepRuns)
    throw InputError(file, "the plan has " + std::to_string(plan.runs()) + " runs, more than the " +
                               std::to_string(kMaxSweepRuns) + " a plan may hold");

  const toml::node* power = root.get("power");
  if (plan.kind == SweepKind::Power) {
    if (!power) throw InputError::at_line(file, 1, "power: a plan of kind \"power\" needs a [power] table");
    const toml::table& p = *power->as_table();
    for (const auto& [k, v] : p) {
      const std::string key = "power." + std::string(k.str());
      if (k.str() == "participants")
        plan.power.participants = power_sizes(r, v);
      else if (k.str() == "replications")
        plan.power.replications = static_cast<int>(r.integer(v, key, 1, 100000));
      else if (k.str() == "seed")
        plan.power.seed = static_cast<std::uint64_t>(r.integer(v, key, 0, INT64_MAX));
      else if (k.str() == "alpha")
        plan.power.alpha = r.number(v, key, 1e-6, 0.5, "a probability");
      else if (k.str() == "target")
        plan.power.target = r.number(v, key, 0.01, 0.999, "a probability");
      else
        r.fail(v, key, "unknown key (expected participants, replications, seed, alpha, target)");
    }
    if (plan.power.participants.empty()) r.fail(*power, "power.participants", "missing");
    for (const SweepCell& c : plan.cells)
      if (c.study.participants < plan.power.participants.back())
        r.fail(*power, "power.participants",
               "the largest N (" + std::to_string(plan.power.participants.back()) + ") is more than cell '" + c.name +
                   "' simulates (" + std::to_string(c.study.participants) + " participants)");
  } else if (power) {
    r.fail(*power, "power", "only a plan of kind \"power\" has a [power] table");
  }

  std::uint64_t h = fnv1a64(text);
  // The populations' texts, not their paths: a clone elsewhere resumes the same sweep.
  for (const auto& [path, toml] : r.populations()) h = fnv1a64(toml, h);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  plan.hash = hex;
  return plan;
}

SweepPlan load_sweep_plan(const std::string& path) {
  return parse_sweep_plan(read_text_file(path, kMaxSettingsFileBytes, "the sweep plan"), path);
}

}  // namespace sh
