#include "steadyhand/study/session_manifest.hpp"

#include "json_problem.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <span>
#include <variant>

namespace sh {

namespace {

constexpr std::array<const char*, 8> kStatusNames = {"pending", "running", "finished",        "aborted",
                                                     "invalid", "cut-off", "failed-to-start", "degraded"};
constexpr const char* kFormat = "steadyhand-session";
constexpr int kManifestVersion = 3;
// What each version added: an older one has none of its keys.
constexpr const char* kRunKeysOfVersion2[] = {"seed"};
constexpr const char* kRunKeysOfVersion3[] = {"validity"};
constexpr const char* kManifestKeysOfVersion2[] = {"protocol_files"};
constexpr const char* kManifestKeysOfVersion3[] = {"validity_rule"};
constexpr const char* kRuleKeys[] = {"max_missed_percent", "max_lateness_p99_us", "max_reruns", "past_max_reruns"};

// A run's fields in the order written, each key once: the writer and the key check go through
// this table (the reader checks each field as it reads it). Method and status are written by name.
using RunMember = std::variant<std::string ManifestRun::*, int ManifestRun::*, double ManifestRun::*,
                               std::uint64_t ManifestRun::*, Method ManifestRun::*, RunStatus ManifestRun::*>;
struct RunField {
  const char* key;
  RunMember member;
};

constexpr RunField kRunFields[] = {{"block", &ManifestRun::block},         {"seed", &ManifestRun::seed},
                                   {"index", &ManifestRun::index},         {"rerun_of", &ManifestRun::rerun_of},
                                   {"pathway", &ManifestRun::pathway},     {"method", &ManifestRun::method},
                                   {"timeout_s", &ManifestRun::timeout_s}, {"status", &ManifestRun::status},
                                   {"reason", &ManifestRun::reason},       {"validity", &ManifestRun::validity},
                                   {"recording", &ManifestRun::recording}, {"utc_start", &ManifestRun::utc_start},
                                   {"utc_end", &ManifestRun::utc_end},     {"duration_s", &ManifestRun::duration_s}};

constexpr auto kRunKeys = [] {
  std::array<const char*, std::size(kRunFields)> keys{};
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = kRunFields[i].key;
  return keys;
}();

constexpr const char* kManifestKeys[] = {
    "format",        "version",        "program_version", "protocol",      "protocol_path",
    "protocol_hash", "protocol_files", "participant_id",  "enrolment",     "order",
    "dry_run",       "device",         "created_utc",     "validity_rule", "runs"};
constexpr const char* kFileKeys[] = {"key", "path", "hash"};

template <class T>
nlohmann::ordered_json value_json(const T& v) {
  return v;
}
nlohmann::ordered_json value_json(Method m) { return std::string(method_name(m)); }
nlohmann::ordered_json value_json(RunStatus s) { return run_status_name(s); }

nlohmann::ordered_json run_json(const ManifestRun& r) {
  nlohmann::ordered_json j;
  for (const RunField& f : kRunFields) j[f.key] = std::visit([&](auto m) { return value_json(r.*m); }, f.member);
  return j;
}

// Every key required, no other: a manifest is written by this program, so anything else means
// it was edited or damaged, and resuming from it could overwrite a finished run.
// `absent`: the keys of later versions that this one does not have.
void check_keys(const nlohmann::json& j, std::span<const char* const> keys, const std::string& where,
                const std::vector<std::string_view>& absent = {}) {
  if (!j.is_object()) throw InputError(where + ": not an object");
  const auto missing = [&](std::string_view k) { return std::find(absent.begin(), absent.end(), k) != absent.end(); };
  for (const char* k : keys)
    if (!missing(k) && !j.contains(k)) throw InputError(where + ": key '" + k + "' is missing");
  for (const auto& [k, v] : j.items()) {
    bool known = false;
    for (const char* x : keys) known = known || (k == x && !missing(k));
    if (!known) throw InputError(where + ": unknown key '" + k + "'");
  }
}

// The keys a manifest of `version` lacks, of the lists of what each later version added.
std::vector<std::string_view> absent_before(int version, std::span<const char* const> of2,
                                            std::span<const char* const> of3) {
  std::vector<std::string_view> out;
  if (version < 2) out.insert(out.end(), of2.begin(), of2.end());
  if (version < 3) out.insert(out.end(), of3.begin(), of3.end());
  return out;
}

// A string of at most `most` bytes.
std::string text(const nlohmann::json& j, const char* key, std::size_t most, const std::string& where) {
  std::string s = j.at(key).get<std::string>();
  if (s.size() > most)
    throw InputError(where + ": " + key + " of " + std::to_string(s.size()) + " bytes: at most " +
                     std::to_string(most));
  return s;
}

// A number in [lo, hi].
double real(const nlohmann::json& j, const char* key, double lo, double hi, const std::string& where) {
  const double d = j.at(key).get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    throw InputError(where + ": " + key + " " + j.at(key).dump() + " is not in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return d;
}

int whole(const nlohmann::json& j, const char* key, int lo, int hi, const std::string& where) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
    throw InputError(where + ": " + key + " " + v.dump() + " is not an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  return static_cast<int>(v.get<std::int64_t>());
}

ValidityRule parse_rule(const nlohmann::json& j, const std::string& where) {
  check_keys(j, kRuleKeys, where);
  ValidityRule r;
  r.max_missed_percent = real(j, "max_missed_percent", 0.0, 100.0, where);
  r.max_lateness_p99_us = real(j, "max_lateness_p99_us", 1e-9, 1e6, where);
  r.max_reruns = whole(j, "max_reruns", 0, 20, where);
  const std::string p = j.at("past_max_reruns").get<std::string>();
  if (p != "degraded" && p != "invalid")
    throw InputError(where + ": past_max_reruns '" + p.substr(0, 32) + "' is not 'degraded' or 'invalid'");
  r.past_max_reruns = p == "invalid" ? PastMaxReruns::Invalid : PastMaxReruns::Degraded;
  return r;
}

// A recording is named by a plain file name of the session folder, never a path.
std::string recording_name(const nlohmann::json& j, const std::string& where) {
  const std::string name = j.at("recording").get<std::string>();
  if (name.empty()) return name;
  if (name.size() > 64 || plain_file_name_problem(name))
    throw InputError(where + ": recording '" + name.substr(0, 64) + "' is not a file name in the session folder");
  return name;
}

ManifestRun parse_run(const nlohmann::json& j, const std::string& where, int version) {
  check_keys(j, kRunKeys, where, absent_before(version, kRunKeysOfVersion2, kRunKeysOfVersion3));
  ManifestRun r;
  r.block = j.at("block").get<std::string>();
  if (r.block != "training" && r.block != "test")
    throw InputError(where + ": block '" + r.block.substr(0, 32) + "' is not 'training' or 'test'");
  if (version > 1) {
    if (!j.at("seed").is_number_unsigned() &&
        !(j.at("seed").is_number_integer() && j.at("seed").get<std::int64_t>() >= 0))
      throw InputError(where + ": seed " + j.at("seed").dump() + " is not an integer >= 0");
    r.seed = j.at("seed").get<std::uint64_t>();
  }
  r.index = whole(j, "index", 1, kMaxSessionRuns, where);
  r.rerun_of = whole(j, "rerun_of", 0, r.index - 1, where);
  r.pathway = text(j, "pathway", kMaxProtocolPathwayBytes, where);
  const std::string m = text(j, "method", 16, where);
  const auto method = parse_method(m);
  if (!method) throw InputError(where + ": unknown method '" + m + "'");
  r.method = *method;
  r.timeout_s = real(j, "timeout_s", 1e-9, 86400.0, where);
  const std::string s = text(j, "status", 32, where);
  const auto status = parse_run_status(s);
  if (!status) throw InputError(where + ": unknown status '" + s + "'");
  r.status = *status;
  r.reason = text(j, "reason", 4096, where);
  if (version > 2) r.validity = text(j, "validity", 4096, where);
  r.recording = recording_name(j, where);
  r.utc_start = text(j, "utc_start", 32, where);
  r.utc_end = text(j, "utc_end", 32, where);
  r.duration_s = real(j, "duration_s", 0.0, 1e9, where);
  return r;
}

std::vector<ProtocolFile> parse_files(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": not an array");
  if (j.size() > static_cast<std::size_t>(kMaxProtocolRuns) + 2)  // itself, the practice, the test pathways
    throw InputError(where + ": " + std::to_string(j.size()) + " files: more than a protocol names");
  std::vector<ProtocolFile> files;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    check_keys(j[i], kFileKeys, at);
    files.push_back({text(j[i], "key", 64, at), text(j[i], "path", 4096, at), text(j[i], "hash", 16, at)});
  }
  return files;
}

// `s` cut to at most `n` bytes, never inside a UTF-8 character.
std::string cut_at_character(std::string s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  s.resize(n);
  return s;
}

}  // namespace

const char* run_status_name(RunStatus s) noexcept { return kStatusNames[static_cast<std::size_t>(s)]; }

std::optional<RunStatus> parse_run_status(std::string_view s) noexcept {
  for (std::size_t i = 0; i < kStatusNames.size(); ++i)
    if (s == kStatusNames[i]) return static_cast<RunStatus>(i);
  return std::nullopt;
}

std::string manifest_json(const Manifest& m) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kManifestVersion;
  j["program_version"] = m.program_version;
  j["protocol"] = m.protocol;
  j["protocol_path"] = m.protocol_path;
  j["protocol_hash"] = m.protocol_hash;
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const ProtocolFile& f : m.protocol_files) files.push_back({{"key", f.key}, {"path", f.path}, {"hash", f.hash}});
  j["protocol_files"] = files;
  j["participant_id"] = m.participant_id;
  j["enrolment"] = m.enrolment;
  j["order"] = m.order;
  j["dry_run"] = m.dry_run;
  j["device"] = m.device;
  j["created_utc"] = m.created_utc;
  j["validity_rule"] = {{"max_missed_percent", m.validity_rule.max_missed_percent},
                        {"max_lateness_p99_us", m.validity_rule.max_lateness_p99_us},
                        {"max_reruns", m.validity_rule.max_reruns},
                        {"past_max_reruns", std::string(past_max_reruns_name(m.validity_rule.past_max_reruns))}};
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const ManifestRun& r : m.runs) runs.push_back(run_json(r));
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

Manifest parse_manifest(std::string_view text_in, const std::string& name) {
  Manifest m;
  try {
    const nlohmann::json j = nlohmann::json::parse(text_in);
    if (!j.is_object() || !j.contains("format") || j.at("format") != kFormat)
      throw InputError(name + ": not a steadyhand session manifest");
    const nlohmann::json& version = j.at("version");
    if (version != 1 && version != 2 && version != kManifestVersion)
      throw InputError(name + ": manifest version " + version.dump().substr(0, 32) +
                       ", this program reads versions 1 to " + std::to_string(kManifestVersion));
    m.version = version.get<int>();
    check_keys(j, kManifestKeys, name, absent_before(m.version, kManifestKeysOfVersion2, kManifestKeysOfVersion3));
    m.program_version = text(j, "program_version", 64, name);
    m.protocol = text(j, "protocol", 64, name);
    m.protocol_path = text(j, "protocol_path", 4096, name);
    m.protocol_hash = text(j, "protocol_hash", 16, name);
    if (m.version > 1) m.protocol_files = parse_files(j.at("protocol_files"), name + ": protocol_files");
    m.participant_id = j.at("participant_id").get<std::string>();
    m.enrolment = whole(j, "enrolment", 0, 1000000, name);
    m.order = text(j, "order", 16, name);
    m.dry_run = j.at("dry_run").get<bool>();
    m.device = text(j, "device", 256, name);
    m.created_utc = text(j, "created_utc", 32, name);
    if (m.version > 2) m.validity_rule = parse_rule(j.at("validity_rule"), name + ": validity_rule");
    const nlohmann::json& runs = j.at("runs");
    if (!runs.is_array()) throw InputError(name + ": 'runs' is not an array");
    if (runs.size() > static_cast<std::size_t>(kMaxSessionRuns))
      throw InputError(name + ": " + std::to_string(runs.size()) + " runs: a session holds at most " +
                       std::to_string(kMaxSessionRuns));
    for (std::size_t i = 0; i < runs.size(); ++i)
      m.runs.push_back(parse_run(runs[i], name + ": runs[" + std::to_string(i) + "]", m.version));
  } catch (const nlohmann::json::exception& e) {
    throw json_file_error(name, e, "not a valid manifest");
  }
  if (!valid_participant_id(m.participant_id))
    throw InputError(name + ": participant_id '" + m.participant_id.substr(0, 40) +
                     "' is not [A-Za-z0-9_-]{1,32} (not beginning with -)");
  return m;
}

bool valid_participant_id(std::string_view id) noexcept {
  if (id.empty() || id.size() > 32 || id.front() == '-') return false;
  for (char c : id)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return false;
  return true;
}

std::string run_label(const Manifest& m, std::size_t i) {
  int n = 0;
  for (const ManifestRun& r : m.runs) n += r.block == m.runs[i].block;
  return (m.runs[i].block == "training" ? "practice run " : "run ") + std::to_string(m.runs[i].index) + " of " +
         std::to_string(n);
}

bool schedule_rerun(Manifest& m, std::size_t i) {
  if (m.runs.size() >= static_cast<std::size_t>(kMaxSessionRuns)) {
    const std::string note = " (not run again: the session holds " + std::to_string(kMaxSessionRuns) + " runs)";
    m.runs[i].reason =
        cut_at_character(manifest_reason(m.runs[i].reason), kMaxManifestReasonBytes - note.size()) + note;
    return false;
  }
  ManifestRun again = m.runs[i];
  again.rerun_of = m.runs[i].rerun_of ? m.runs[i].rerun_of : m.runs[i].index;
  again.status = RunStatus::Pending;
  again.reason.clear();
  again.validity.clear();
  again.recording.clear();
  again.utc_start.clear();
  again.utc_end.clear();
  again.duration_s = 0.0;
  // After the last run of the same block.
  std::size_t at = 0;
  int last = 0;
  for (std::size_t k = 0; k < m.runs.size(); ++k)
    if (m.runs[k].block == again.block) at = k + 1, last = std::max(last, m.runs[k].index);
  again.index = last + 1;
  m.runs.insert(m.runs.begin() + static_cast<std::ptrdiff_t>(at), again);
  return true;
}

std::string manifest_reason(std::string reason) {
  // One line of text: a control character would take six bytes of JSON.
  for (char& c : reason)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return cut_at_character(std::move(reason), kMaxManifestReasonBytes);
}

int reruns_of_cell(const Manifest& m, std::size_t i) {
  const ManifestRun& r = m.runs[i];
  const int first = r.rerun_of ? r.rerun_of : r.index;
  int n = 0;
  for (const ManifestRun& x : m.runs) n += x.block == r.block && x.rerun_of == first;
  return n;
}

std::optional<std::size_t> next_run(const Manifest& m) {
  for (std::size_t i = 0; i < m.runs.size(); ++i)
    if (m.runs[i].status == RunStatus::Pending || m.runs[i].status == RunStatus::Running) return i;
  return std::nullopt;
}

}  // namespace sh
