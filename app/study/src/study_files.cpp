#include "steadyhand/study/study_files.hpp"

#include "json_problem.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/sim_handle.hpp"
#include "steadyhand/study/protocol.hpp"
#include "steadyhand/study/stats.hpp"
#include "steadyhand/study/study_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

namespace sh {

std::string study_population_hash(std::string_view population_toml) { return protocol_hash(population_toml); }

std::string study_json(const StudyDescription& d) {
  const StudyOptions& o = d.options;
  nlohmann::ordered_json j;
  j["participants"] = o.participants;
  j["pathways"] = o.pathways;
  j["seed"] = o.seed;
  j["deformation_speed_mm_s"] = o.deformation_speed_mm_s;
  j["theta"] = o.theta ? nlohmann::ordered_json(*o.theta) : nlohmann::ordered_json(nullptr);
  if (o.arm_stiffness_N_mm) j["arm_stiffness_N_mm"] = *o.arm_stiffness_N_mm;
  if (o.walk) j["walk"] = walk_reading_name(*o.walk);
  nlohmann::ordered_json methods = nlohmann::ordered_json::array();
  for (Method m : o.methods) methods.push_back(std::string(method_name(m)));
  j["methods"] = methods;
  j["population_hash"] = d.population_hash;
  j["shard_index"] = o.shard_index;
  j["shard_count"] = o.shard_count;
  return j.dump(2) + "\n";
}

namespace {

// study.json's keys, each read once: a study.json is written by this program, so another key, a
// wrong type or a value out of range means it was edited or damaged, and a merge would go wrong.
class StudyJsonReader {
 public:
  StudyJsonReader(const nlohmann::json& j, const std::string& name) : j_(j), name_(name) {}

  const nlohmann::json* find(const char* key) {
    const auto it = j_.find(key);
    if (it == j_.end()) return nullptr;
    ++read_;
    return &*it;
  }
  const nlohmann::json& at(const char* key) {
    const nlohmann::json* v = find(key);
    if (!v) fail(key, "missing");
    return *v;
  }
  // An integer in lo..hi, however the JSON spells it (a negative one, one past 2^64, 1e3).
  long long integer(const char* key, long long lo, long long hi) {
    const nlohmann::json& v = at(key);
    const std::string want = "must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (v.is_number_unsigned()) {
      const std::uint64_t u = v.get<std::uint64_t>();
      if (u <= static_cast<std::uint64_t>(hi) && static_cast<long long>(u) >= lo) return static_cast<long long>(u);
    } else if (v.is_number_integer()) {
      const std::int64_t i = v.get<std::int64_t>();
      if (i >= lo && i <= hi) return i;
    }
    fail(key, want + ", not " + shown(v));
  }
  std::uint64_t seed(const char* key) {
    const nlohmann::json& v = at(key);
    if (!v.is_number_unsigned()) fail(key, "must be an integer in 0..2^64-1, not " + shown(v));
    return v.get<std::uint64_t>();
  }
  double real(const nlohmann::json& v, const char* key, double lo, double hi) {
    const double d = v.is_number() ? v.get<double>() : std::nan("");
    if (!(d >= lo && d <= hi))
      fail(key, "must be a number in [" + format_double(lo) + ", " + format_double(hi) + "], not " + shown(v));
    return d;
  }
  std::string text(const char* key) {
    const nlohmann::json& v = at(key);
    if (!v.is_string()) fail(key, "must be a string, not " + shown(v));
    return v.get<std::string>();
  }
  void no_other_keys() const {
    if (read_ == j_.size()) return;
    for (const auto& [k, v] : j_.items())
      if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) fail(k.c_str(), "unknown key");
  }
  [[noreturn]] void fail(const char* key, const std::string& problem) const {
    throw InputError(name_, "key '" + std::string(key).substr(0, 64) + "': " + problem);
  }

 private:
  static std::string shown(const nlohmann::json& v) {
    const std::string s = v.dump();
    return s.size() <= 40 ? s : s.substr(0, 40) + "...";
  }
  static constexpr std::array<const char*, 11> kKeys = {
      "participants",    "pathways",           "seed",       "deformation_speed_mm_s",
      "theta",           "arm_stiffness_N_mm", "walk",       "methods",
      "population_hash", "shard_index",        "shard_count"};

  const nlohmann::json& j_;
  const std::string& name_;
  std::size_t read_ = 0;
};

std::vector<Method> methods_of(StudyJsonReader& r, const nlohmann::json& v) {
  if (!v.is_array() || v.empty()) r.fail("methods", "must be a list of method names, at least one");
  std::vector<std::string> names;
  for (const nlohmann::json& m : v) {
    if (!m.is_string()) r.fail("methods", "must be a list of method names, not " + m.dump().substr(0, 40));
    names.push_back(m.get<std::string>());
  }
  try {
    return parse_study_methods(names);
  } catch (const InputError& e) {
    r.fail("methods", e.what());
  }
}

void read_constraint_settings(StudyJsonReader& r, StudyOptions& o) {
  if (const nlohmann::json& t = r.at("theta"); !t.is_null()) o.theta = r.real(t, "theta", 0.0, std::numbers::pi / 2);
  if (const nlohmann::json* k = r.find("arm_stiffness_N_mm")) {
    HandleSettings h;
    h.coupling_N_mm = r.real(*k, "arm_stiffness_N_mm", 0.0, std::numeric_limits<double>::max());
    try {
      validate(h);
    } catch (const InputError& e) {
      r.fail("arm_stiffness_N_mm", e.what());
    }
    o.arm_stiffness_N_mm = h.coupling_N_mm;
  }
  // Optional: a study that kept each pathway's own walk has no key.
  if (const nlohmann::json* w = r.find("walk")) {
    if (w->is_string()) o.walk = parse_walk_reading(w->get<std::string>());
    if (!o.walk) r.fail("walk", "must be \"persistent:TURN_RATE\" or \"memoryless:UPDATE_HZ\"");
  }
}

}  // namespace

StudyDescription parse_study_json(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw json_file_error(name, e, "not a study.json");
  }
  if (!j.is_object()) throw InputError(name, "not a study.json (not a JSON object)");
  StudyJsonReader r(j, name);
  StudyDescription d;
  StudyOptions& o = d.options;
  o.participants = static_cast<int>(r.integer("participants", 1, kMaxStudyParticipants));
  o.pathways = static_cast<int>(r.integer("pathways", 1, kBuiltinPathwayCount));
  o.seed = r.seed("seed");
  o.deformation_speed_mm_s =
      r.real(r.at("deformation_speed_mm_s"), "deformation_speed_mm_s", 0.0, kMaxDeformationSpeedMmS);
  read_constraint_settings(r, o);
  o.methods = methods_of(r, r.at("methods"));
  d.population_hash = r.text("population_hash");
  if (d.population_hash.size() != 16 || d.population_hash.find_first_not_of("0123456789abcdef") != std::string::npos)
    r.fail("population_hash", "must be 16 lower-case hex digits");
  o.shard_count = static_cast<int>(r.integer("shard_count", 1, kMaxStudyShards));
  o.shard_index = static_cast<int>(r.integer("shard_index", 0, o.shard_count - 1));
  r.no_other_keys();
  o.jobs = 0;
  return d;
}

std::string sweep_markdown(const StudyOptions& base,
                           const std::vector<std::pair<std::string, std::vector<StudyRow>>>& results, bool theta) {
  std::ostringstream md;
  md << "# steadyhand study sweep: " << (theta ? "apex angle theta (DFC6)" : "deformation speed") << "\n\n";
  md << base.participants << " participants x " << base.pathways
     << " pathways per study; each study's full report is in its folder.\n\n";
  md << "| " << (theta ? "theta" : "speed") << " |";
  for (Method m : base.methods)
    md << " " << method_name(m) << " separation (mm) | " << method_name(m) << " contact (%) |";
  md << "\n|---|";
  for (std::size_t i = 0; i < base.methods.size(); ++i) md << "---|---|";
  md << "\n";
  for (const auto& [label, rows] : results) {
    md << "| " << label.substr(label.find('-') + 1) << " |";
    for (Method m : base.methods) {
      std::vector<double> sep, con;
      for (const StudyRow& r : rows)
        if (r.job.method == m) sep.push_back(r.result.mean_separation_mm), con.push_back(r.result.contact_percent);
      char b[96];
      std::snprintf(b, sizeof b, " %.2f ± %.2f | %.1f ± %.1f |", stats::mean(sep), stats::stdev(sep), stats::mean(con),
                    stats::stdev(con));
      md << b;
    }
    md << "\n";
  }
  if (!theta)
    md << "\nThe paper predicts that faster deformation widens the gap between FC6 and the methods with redirection "
          "(DFC3T, DFC6).\n";
  return md.str();
}

}  // namespace sh
