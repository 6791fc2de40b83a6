// `steadyhand info`: what a replay file holds, without re-simulating it. The facts are gathered
// once, as the JSON object of --json; the text form is printed from that object, so that both
// always hold the same fields.
#include "steadyhand/cli/cmd_info.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/study/session_manifest.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace sh {

namespace {

using json = nlohmann::ordered_json;

std::string or_none(const std::string& s) { return s.empty() ? "none" : s; }

// A measure in fixed notation, or in the shortest exact form when it is too large for that to be
// readable (the timing's lateness has no bound: %.1f of 1e308 is 310 characters).
std::string fixed(const char* format, double v) { return std::fabs(v) < 1e15 ? fmt(format, v) : format_double(v); }

std::string str(const json& j) { return j.get<std::string>(); }
unsigned long long u64(const json& j) { return j.get<unsigned long long>(); }

// The header's run information (format version 2); null in version 1.
json run_json(const ReplayHeader& h) {
  if (h.format_version < 2) return nullptr;
  const RunInfo& r = h.run;
  return {{"origin", r.origin},       {"participant_id", r.participant_id}, {"utc_start", r.utc_start},
          {"protocol", r.protocol},   {"protocol_hash", r.protocol_hash},   {"block", r.block},
          {"run_index", r.run_index}, {"run_count", r.run_count},           {"blind", r.blind}};
}

// The summary record: null when the file has none (or is of version 1, which has no summaries).
json summary_json(const ReplayReader& r) {
  const std::optional<RunSummary>& s = r.summary();
  if (r.header().format_version < 2 || !s) return nullptr;
  json j = {{"phase", s->phase},
            {"ticks", s->ticks},
            {"recomputed", s->recomputed},
            {"utc_end", s->utc_end},
            {"mean_separation_mm", s->mean_separation_mm},
            {"contact_percent", s->contact_percent},
            {"mean_power_mW", s->mean_power_mW},
            {"energy_absorbed_mJ", s->energy_absorbed_mJ},
            {"completion_s", s->completion_s < 0 ? json(nullptr) : json(s->completion_s)},
            {"timing", nullptr}};
  if (s->timing) {
    const LoopTimingSummary& t = *s->timing;
    j["timing"] = {{"ticks", t.ticks},
                   {"missed_deadlines", t.missed_deadlines},
                   {"lateness_p99_us", t.lateness_p99_us},
                   {"lateness_max_us", t.lateness_max_us},
                   {"device_lost", t.device_lost}};
  }
  return j;
}

// A recording of an experiment's session folder: what its manifest says of the run (its status,
// and which validity rule it met or broke). null for a recording elsewhere; "run" null when the
// manifest does not list it, "error" set when the manifest cannot be read.
json session_json(const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path manifest = fs::path(file).parent_path() / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) return nullptr;
  json j = {{"manifest", manifest.string()}, {"run", nullptr}, {"error", nullptr}};
  std::string name = fs::path(file).filename().string();
  try {
    const Manifest m =
        parse_manifest(read_text_file(manifest.string(), kMaxSettingsFileBytes, "the manifest"), manifest.string());
    for (const ManifestRun& r : m.runs) {
      if (r.recording != name && r.recording + ".partial" != name) continue;
      const ValidityRule& v = m.validity_rule;
      j["run"] = {{"status", run_status_name(r.status)},
                  {"reason", r.reason},
                  {"validity", r.validity},
                  {"rule",
                   {{"max_missed_percent", v.max_missed_percent},
                    {"max_lateness_p99_us", v.max_lateness_p99_us},
                    {"max_reruns", v.max_reruns},
                    {"past_max_reruns", std::string(past_max_reruns_name(v.past_max_reruns))}}}};
      break;
    }
  } catch (const InputError& e) {
    j["error"] = e.what();
  }
  return j;
}

json info_json(const std::string& file) {
  ReplayReader r(ReplaySource::open(file), file);
  DecodedChunk d;
  std::uint64_t keyframes = 0;
  while (r.next(d)) keyframes += d.keyframes.size();
  const ReplayHeader& h = r.header();
  const SessionConfig& cfg = h.config;
  const ReplayTail& t = r.tail();
  const double dt = cfg.params.dt;
  json j;
  j["file"] = file;
  j["bytes"] = r.size();
  j["format_version"] = h.format_version;
  j["program_version"] = h.program_version;
  j["run"] = run_json(h);
  j["device"] = h.device;
  j["input"] = input_kind_name(cfg.input);
  j["pathway"] = {{"name", cfg.pathway.name}, {"control_points", cfg.pathway.points.size()}};
  j["method"] = std::string(method_name(cfg.method));
  j["theta"] = cfg.params.theta;
  j["seed"] = cfg.seed;
  j["tangent"] = tangent_mode_name(cfg.pathway.tangent);
  j["ticks"] = t.ticks;
  j["duration_s"] = static_cast<double>(t.ticks) * dt;
  j["dt_s"] = dt;
  j["chunks"] = t.chunks;
  j["ticks_per_chunk"] = h.ticks_per_chunk;
  j["keyframes"] = keyframes;
  j["keyframe_interval"] = h.keyframe_interval;
  j["header_bytes"] = r.header_end();
  j["footer"] = t.has_footer ? json{{"ticks", t.footer.tick_count}, {"final_state_hash", hex64(t.footer.final_hash)}}
                             : json(nullptr);
  j["summary"] = summary_json(r);
  j["session"] = session_json(file);
  j["status"] = r.complete() ? "complete" : t.problem.empty() ? "cut off" : "damaged tail";
  j["problem"] = r.complete() ? json(nullptr) : json(r.tail_message());
  return j;
}

void print_run(const json& j) {
  if (j["format_version"].get<int>() < 2) {
    std::printf("run:         format version 1 (no run information)\n");
    return;
  }
  const json& r = j["run"];
  std::printf("run:         origin %s, participant %s, utc start %s\n", or_none(str(r["origin"])).c_str(),
              or_none(str(r["participant_id"])).c_str(),
              str(r["utc_start"]).empty() ? "none (no wall clock)" : str(r["utc_start"]).c_str());
  const int index = r["run_index"], count = r["run_count"];
  if (!str(r["protocol"]).empty() || !str(r["block"]).empty() || index > 0) {
    std::string where = "protocol " + or_none(str(r["protocol"]));
    if (!str(r["protocol_hash"]).empty()) where += " (hash " + str(r["protocol_hash"]) + ")";
    if (!str(r["block"]).empty()) where += ", " + str(r["block"]) + " block";
    if (index > 0) where += ", run " + std::to_string(index);
    if (count > 0) where += " of " + std::to_string(count);
    std::printf("experiment:  %s, %s\n", where.c_str(), r["blind"].get<bool>() ? "blind" : "not blind");
  } else if (r["blind"].get<bool>()) {
    std::printf("experiment:  blind\n");
  }
}

void print_summary(const json& j) {
  if (j["format_version"].get<int>() < 2) return;
  const json& s = j["summary"];
  if (s.is_null()) {
    const std::string status = j["status"];
    const char* why = status == "complete" ? ""
                      : status == "cut off"
                          ? " (no footer: the run was cut off; `steadyhand repair` recomputes the metrics)"
                          : " (the tail is damaged, below; `steadyhand repair` recomputes the metrics)";
    std::printf("summary:     none%s\n", why);
    return;
  }
  std::printf("summary:     %s after %llu ticks%s%s%s\n", str(s["phase"]).c_str(), u64(s["ticks"]),
              s["recomputed"].get<bool>() ? ", recomputed by re-simulation (the run was cut off)" : "",
              str(s["utc_end"]).empty() ? "" : ", utc end ", str(s["utc_end"]).c_str());
  std::printf(
      "metrics:     mean separation %s mm, contact %s %%, mean power %s mW, energy absorbed %s mJ, "
      "completion %s\n",
      fixed("%.4f", s["mean_separation_mm"]).c_str(), fixed("%.2f", s["contact_percent"]).c_str(),
      fixed("%.4f", s["mean_power_mW"]).c_str(), fixed("%.4f", s["energy_absorbed_mJ"]).c_str(),
      s["completion_s"].is_null() ? "none" : (fixed("%.3f", s["completion_s"]) + " s").c_str());
  const json& t = s["timing"];
  if (t.is_null()) {
    std::printf("timing:      none (no haptic loop clock)\n");
    return;
  }
  std::printf("timing:      %llu ticks, %llu missed deadlines, lateness p99 %s us, max %s us%s\n", u64(t["ticks"]),
              u64(t["missed_deadlines"]), fixed("%.1f", t["lateness_p99_us"]).c_str(),
              fixed("%.1f", t["lateness_max_us"]).c_str(), t["device_lost"].get<bool>() ? ", the device was lost" : "");
}

void print_session_run(const json& j) {
  const json& s = j["session"];
  if (s.is_null()) return;
  if (!s["error"].is_null()) {
    std::printf("session:     its folder's manifest.json cannot be read: %s\n", str(s["error"]).c_str());
    return;
  }
  const json& r = s["run"];
  if (r.is_null()) {
    std::printf("session:     not a run of its folder's manifest.json\n");
    return;
  }
  const json& v = r["rule"];
  std::printf("session:     %s%s%s; rule (max missed %s %%, lateness p99 %s us, %d re-runs a cell, then %s): %s\n",
              str(r["status"]).c_str(), str(r["reason"]).empty() ? "" : ": ", str(r["reason"]).c_str(),
              format_double(v["max_missed_percent"]).c_str(), format_double(v["max_lateness_p99_us"]).c_str(),
              v["max_reruns"].get<int>(), str(v["past_max_reruns"]).c_str(),
              str(r["validity"]).empty() ? "not judged (no haptic loop timing)" : str(r["validity"]).c_str());
}

void print_text(const json& j) {
  std::printf("file:        %s (%llu bytes)\n", str(j["file"]).c_str(), u64(j["bytes"]));
  std::printf("format:      steadyhand replay version %u, recorded by steadyhand %s\n",
              j["format_version"].get<unsigned>(), str(j["program_version"]).c_str());
  print_run(j);
  std::printf("device:      %s (%s)\n", str(j["device"]).c_str(), str(j["input"]).c_str());
  std::printf("session:     pathway '%s' (%llu control points), %s, theta %s rad, seed %llu, %s tangent\n",
              str(j["pathway"]["name"]).c_str(), u64(j["pathway"]["control_points"]), str(j["method"]).c_str(),
              format_double(j["theta"]).c_str(), u64(j["seed"]), str(j["tangent"]).c_str());
  std::printf("duration:    %llu ticks = %s s at dt %s s\n", u64(j["ticks"]), format_double(j["duration_s"]).c_str(),
              format_double(j["dt_s"]).c_str());
  std::printf("chunks:      %llu (up to %llu ticks each), %llu keyframes (every %llu ticks and at each chunk end)\n",
              u64(j["chunks"]), u64(j["ticks_per_chunk"]), u64(j["keyframes"]), u64(j["keyframe_interval"]));
  std::printf("header:      %llu bytes\n", u64(j["header_bytes"]));
  if (const json& f = j["footer"]; !f.is_null())
    std::printf("footer:      %llu ticks, final state hash %s\n", u64(f["ticks"]), str(f["final_state_hash"]).c_str());
  else
    std::printf("footer:      none\n");
  print_summary(j);
  print_session_run(j);
  const std::string status = j["status"];
  std::printf("status:      %s\n", status == "cut off" ? "cut off (no footer)" : status.c_str());
}

}  // namespace

void InfoArgs::add_options(CLI::App& c) {
  c.add_option("file", file, "The replay file")->required();
  c.add_flag("--json", json,
             "Print one JSON object with every field of the text form (the same exit code and error line)");
}

int run(const InfoArgs& a) {
  const json j = info_json(a.file);
  if (a.json)
    // A file name that is not UTF-8 is shown with U+FFFD, not refused by the JSON writer.
    std::printf("%s\n", j.dump(2, ' ', false, json::error_handler_t::replace).c_str());
  else
    print_text(j);
  if (j["status"] == "complete") return 0;
  std::fflush(stdout);
  std::fprintf(stderr, "steadyhand: error: %s\n", str(j["problem"]).c_str());
  return 2;
}

}  // namespace sh
