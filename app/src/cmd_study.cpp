#include "steadyhand/app/assets.hpp"
#include "steadyhand/app/boxplot.hpp"
#include "steadyhand/app/commands.hpp"
#include "steadyhand/app/study.hpp"
#include "steadyhand/devices/participant.hpp"
#include "steadyhand/devices/participant_run.hpp"
#include "steadyhand/engine/atomic_file.hpp"
#include "steadyhand/engine/errors.hpp"
#include "steadyhand/engine/number_format.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace sh {

namespace {

namespace fs = std::filesystem;

const char* kCalibration =
    "The simulated participants come from the default ParticipantPopulation "
    "(devices/include/steadyhand/devices/participant.hpp). Its ranges were calibrated against the "
    "paper's unconstrained (UC) row only: a realistic unassisted difficulty. The other four rows are "
    "predictions of the model: nothing was tuned to match them.";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  AtomicFile f(p.string());
  f.write(text);
  f.commit();
}

// The study's own description, kept beside the results so that shards can be merged and checked.
std::string options_json(const StudyOptions& o) {
  nlohmann::ordered_json j;
  j["participants"] = o.participants;
  j["pathways"] = o.pathways;
  j["seed"] = o.seed;
  j["deformation_speed_mm_s"] = o.deformation_speed_mm_s;
  j["theta"] = o.theta ? nlohmann::ordered_json(*o.theta) : nlohmann::ordered_json(nullptr);
  j["shard_index"] = o.shard_index;
  j["shard_count"] = o.shard_count;
  return j.dump(2) + "\n";
}

StudyOptions parse_options_json(const std::string& text, const std::string& name) {
  StudyOptions o;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    o.participants = j.at("participants").get<int>();
    o.pathways = j.at("pathways").get<int>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.deformation_speed_mm_s = j.at("deformation_speed_mm_s").get<double>();
    if (!j.at("theta").is_null()) o.theta = j.at("theta").get<double>();
    o.shard_index = j.at("shard_index").get<int>();
    o.shard_count = j.at("shard_count").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name + ": not a study.json (" + e.what() + ")");
  }
  return o;
}

void write_outputs(const StudyOptions& o, std::vector<StudyRow> rows, const fs::path& dir) {
  fs::create_directories(dir);
  write_text(dir / "study.json", options_json(o));
  write_text(dir / "runs.csv", runs_csv(rows));
  write_text(dir / "summary.json", summary_json(o, rows));
  write_text(dir / "report.md", report_md(o, rows, kCalibration));
  // Box plots per method, with the paper's means as markers.
  const double paper_sep[] = {0.14, 1.20, 0.17, 1.06, 1.57}, paper_con[] = {82.2, 23.4, 82.1, 34.0, 12.8};
  std::vector<BoxSeries> sep, con;
  for (Method m : o.methods) {
    BoxSeries s{std::string(method_name(m)), {}, paper_sep[static_cast<int>(m)]};
    BoxSeries c{std::string(method_name(m)), {}, paper_con[static_cast<int>(m)]};
    for (const StudyRow& r : rows)
      if (r.job.method == m) s.values.push_back(r.result.mean_separation_mm), c.values.push_back(r.result.contact_percent);
    sep.push_back(std::move(s));
    con.push_back(std::move(c));
  }
  write_png((dir / "separation.png").string(), box_plot("Mean ring-pathway separation per run", "separation (mm)", sep));
  write_png((dir / "contact.png").string(), box_plot("Contact percentage per run", "contact (%)", con));
}

void print_progress(std::size_t done, std::size_t total, std::chrono::steady_clock::time_point t0) {
  if (!::isatty(STDERR_FILENO)) return;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double left = done ? el * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  constexpr int kBar = 30;
  const int fill = total ? static_cast<int>(kBar * done / total) : kBar;
  std::fprintf(stderr, "\rstudy [%.*s%*s] %zu/%zu runs, %.0f s elapsed, ~%.0f s left ", fill,
               "##############################", kBar - fill, "", done, total, el, left);
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace

void add_study_command(CLI::App& app, CommandList& out) {
  struct Opts {
    StudyOptions study;
    std::string out, shard, assets;
    std::optional<double> theta;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "study", "Re-run the paper's experiment with simulated participants: participants x pathways x the five "
               "methods, in a randomised order per participant, in parallel; writes runs.csv, summary.json, "
               "report.md, separation.png and contact.png.");
  c->add_option("--participants", o->study.participants, "Simulated participants")->capture_default_str()->check(CLI::Range(1, 1000));
  c->add_option("--pathways", o->study.pathways, "Built-in pathways 1..N")->capture_default_str()->check(CLI::Range(1, kBuiltinPathwayCount));
  c->add_option("--seed", o->study.seed, "Study seed")->capture_default_str();
  c->add_option("--deformation-speed", o->study.deformation_speed_mm_s, "Control-point speed of the wire's walk, mm/s")
      ->capture_default_str()->check(CLI::Range(0.0, 500.0));
  c->add_option("--theta", o->theta, "Apex angle for DFC3T, DFC3R and DFC6, rad in [0, pi/2] (default 0.4)");
  c->add_option("--jobs,-j", o->study.jobs, "Worker threads (default: all cores)")->check(CLI::Range(0, 256));
  c->add_option("--shard", o->shard, "Run share I of N (I/N, 0-based) for a sweep over several machines");
  c->add_option("--assets", o->assets, "Assets folder");
  c->add_option("--out", o->out, "Output folder")->required();
  out.push_back({c, [o] {
                   StudyOptions s = o->study;
                   if (o->theta) {
                     DfcParams p;
                     p.theta = *o->theta;
                     if (std::string e = validation_error(p); !e.empty()) throw InputError("--theta: " + e);
                     s.theta = o->theta;
                   }
                   if (!o->shard.empty()) {
                     int i = -1, n = -1;
                     char tail = 0;
                     if (std::sscanf(o->shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n)
                       throw InputError("--shard '" + o->shard + "': expected I/N with 0 <= I < N, e.g. 0/4");
                     s.shard_index = i;
                     s.shard_count = n;
                   }
                   const std::string assets = assets_dir(o->assets);
                   std::vector<PathwaySpec> specs;
                   for (int w = 1; w <= s.pathways; ++w) specs.push_back(load_pathway_spec(builtin_pathway_path(w, assets)));
                   const ParticipantPopulation population;
                   const auto run = [&](const StudyJob& j) {
                     SessionConfig cfg;
                     cfg.pathway = specs[static_cast<std::size_t>(j.pathway - 1)];
                     cfg.pathway.walk.speed_mm_s = s.deformation_speed_mm_s;
                     cfg.method = j.method;
                     if (s.theta) cfg.params.theta = *s.theta;
                     // The same wire walk for every method of a (participant, pathway): a paired design.
                     cfg.seed = Rng::derive(s.seed, 1000u * static_cast<std::uint64_t>(j.participant) + j.pathway);
                     cfg.rules.timeout_s = 120.0;
                     const ParticipantParams params = population.sample(s.seed, static_cast<std::uint64_t>(j.participant));
                     const ParticipantRunResult r = run_participant(cfg, params, participant_seed(s.seed, j.participant));
                     StudyResult res;
                     res.completed = r.phase == Phase::Completed;
                     res.mean_separation_mm = r.metrics.mean_separation_mm();
                     res.contact_percent = r.metrics.contact_percent();
                     res.mean_power_mW = r.metrics.mean_power_mW();
                     res.energy_absorbed_mJ = r.metrics.energy_absorbed_mJ;
                     res.completion_s = r.metrics.completion_s;
                     res.state_hash = r.final_state_hash;
                     return res;
                   };
                   const auto t0 = std::chrono::steady_clock::now();
                   const std::vector<StudyRow> rows =
                       run_study(s, run, [&](std::size_t d, std::size_t n) { print_progress(d, n, t0); });
                   write_outputs(s, rows, o->out);
                   const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                   std::printf("study: %zu runs in %.1f s -> %s/{runs.csv,summary.json,report.md,separation.png,contact.png}\n",
                               rows.size(), el, o->out.c_str());
                   return 0;
                 }});

  // study-merge
  auto m = std::make_shared<std::pair<std::vector<std::string>, std::string>>();
  CLI::App* mc = app.add_subcommand("study-merge", "Combine the output folders of `study --shard I/N` runs into the "
                                                   "files one machine would have written.");
  mc->add_option("dirs", m->first, "Shard output folders")->required();
  mc->add_option("--out", m->second, "Output folder")->required();
  out.push_back({mc, [m] {
                   std::optional<StudyOptions> base;
                   std::vector<StudyRow> rows;
                   std::vector<bool> seen;
                   for (const std::string& d : m->first) {
                     StudyOptions so = parse_options_json(slurp(fs::path(d) / "study.json"), d + "/study.json");
                     if (!base) {
                       base = so;
                       seen.assign(static_cast<std::size_t>(so.shard_count), false);
                     }
                     if (so.participants != base->participants || so.pathways != base->pathways || so.seed != base->seed ||
                         so.deformation_speed_mm_s != base->deformation_speed_mm_s || so.theta != base->theta ||
                         so.shard_count != base->shard_count)
                       throw InputError(d + "/study.json: a shard of a different study than " + m->first.front());
                     if (seen[static_cast<std::size_t>(so.shard_index)])
                       throw InputError(d + ": shard " + std::to_string(so.shard_index) + " given twice");
                     seen[static_cast<std::size_t>(so.shard_index)] = true;
                     for (StudyRow& r : parse_runs_csv(slurp(fs::path(d) / "runs.csv"), d + "/runs.csv")) rows.push_back(r);
                   }
                   for (std::size_t i = 0; i < seen.size(); ++i)
                     if (!seen[i]) throw InputError("study-merge: shard " + std::to_string(i) + "/" + std::to_string(seen.size()) + " is missing");
                   StudyOptions whole = *base;
                   whole.shard_index = 0;
                   whole.shard_count = 1;
                   // Canonical order: (participant, pathway, method).
                   const auto key = [&](const StudyRow& r) {
                     return (r.job.participant * whole.pathways + (r.job.pathway - 1)) * 5 + static_cast<int>(r.job.method);
                   };
                   std::sort(rows.begin(), rows.end(), [&](const StudyRow& a, const StudyRow& b) { return key(a) < key(b); });
                   write_outputs(whole, rows, m->second);
                   std::printf("study-merge: %zu runs from %zu shards -> %s\n", rows.size(), m->first.size(), m->second.c_str());
                   return 0;
                 }});
}

}  // namespace sh
