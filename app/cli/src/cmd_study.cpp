#include "steadyhand/cli/cmd_study.hpp"
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/output_folder.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/cli/report_files.hpp"
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/devices/participant/run.hpp"
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/replays/format.hpp"
#include "steadyhand/replays/writer.hpp"
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/study.hpp"
#include "steadyhand/study/study_files.hpp"
#include "steadyhand/study/study_recorded.hpp"
#include "steadyhand/study/study_run.hpp"

#include <unistd.h>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <tuple>

namespace sh {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& p, const std::string& text) { write_file_atomically(p.string(), text); }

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

void make_folder(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw InputError(p.string(), "cannot make the folder: " + ec.message());
}

// One study into `out_dir` (a folder being built), named `shown` in what it prints; with
// `diagnostics`, report.md's "Diagnostics" section too (study_diagnostics).
std::vector<StudyRow> execute(const StudyOptions& s, const ParticipantPopulation& population, const std::string& assets,
                              const fs::path& out_dir, const std::string& shown, bool diagnostics = false) {
  const std::vector<PathwaySpec> specs = study_pathways(s, assets);
  std::vector<std::string> names;
  for (const PathwaySpec& p : specs) names.push_back(p.name);
  // Every run's recording beside runs.csv, so that any run can be replayed and rendered.
  make_folder(out_dir / "runs");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<StudyRow> rows = run_recorded_study(
      s, population, specs, out_dir.string(), [&](std::size_t d, std::size_t n) { print_progress(d, n, t0); });
  // The population beside the results, so that the study can be re-run as it was, and its hash
  // in study.json, so that study-merge can tell shards of another population.
  const std::string population_toml = participant_population_toml(population);
  write_text(out_dir / "study.json", study_json({s, study_population_hash(population_toml)}));
  write_text(out_dir / "population.toml", population_toml);
  // The diagnostics' own runs are not the study's: left out of the time printed.
  const auto d0 = std::chrono::steady_clock::now();
  const std::vector<ReportDiagnostic> diagnosed =
      diagnostics ? study_diagnostics(s, population, specs) : std::vector<ReportDiagnostic>{};
  const auto diagnosing = std::chrono::steady_clock::now() - d0;
  write_report_files(report_runs_of_study(s, rows, names), out_dir.string(), study_wire_motion(s, specs), {}, {},
                     diagnosed);
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0 - diagnosing).count();
  std::printf("study: %zu runs in %.1f s -> %s/{runs.csv,summary.json,report.md,separation.png,contact.png}\n",
              rows.size(), el, shown.c_str());
  if (diagnostics)
    std::printf(
        "study: diagnostics: %zu participant-pathways run three more ways; friction could block %.0f %% of "
        "UC's contact (report.md, \"Diagnostics\")\n",
        diagnosed.size(), 100.0 * report_diagnostic_means(diagnosed).blockable_share);
  return rows;
}

// --theta and --shard over the parsed options.
StudyOptions study_options(const StudyArgs& a) {
  StudyOptions s = a.study;
  if (a.theta) {
    DfcParams p;
    p.theta = *a.theta;
    if (MaybeProblem e = validation_error(p)) throw InputError("--theta: " + e->message);
    s.theta = a.theta;
  }
  if (a.arm_stiffness) {
    HandleSettings h;
    h.coupling_N_mm = *a.arm_stiffness;
    try {
      validate(h);
    } catch (const InputError& e) {
      throw InputError(std::string("--arm-stiffness: ") + e.what());
    }
    s.arm_stiffness_N_mm = a.arm_stiffness;
  }
  s.walk = walk_option(a.walk);
  if (!a.shard.empty())
    std::tie(s.shard_index, s.shard_count) = parse_shard_option("--shard", a.shard, kMaxStudyShards);
  if (!a.methods.empty()) {
    try {
      s.methods = parse_study_methods(a.methods);
    } catch (const InputError& e) {
      throw InputError(std::string("--methods: ") + e.what());
    }
  }
  return s;
}

// A sweep: one study per value in its own folder, and a comparison in sweep.md.
void run_sweep(const StudyArgs& a, const StudyOptions& s, const ParticipantPopulation& population,
               const std::string& assets, const fs::path& out_dir) {
  std::vector<std::pair<std::string, std::vector<StudyRow>>> results;
  StudyOptions base = s;
  if (!a.theta_sweep.empty()) base.methods.assign(1, Method::DFC6);
  const std::vector<double>& values = a.speeds.empty() ? a.theta_sweep : a.speeds;
  for (double v : values) {
    StudyOptions one = base;
    std::string label;
    if (a.speeds.empty()) {
      DfcParams p;
      p.theta = v;
      if (MaybeProblem e = validation_error(p)) throw InputError("--theta-sweep: " + e->message);
      one.theta = v;
      label = "theta-" + format_double(v);
    } else {
      one.deformation_speed_mm_s = v;
      label = "speed-" + format_double(v);
    }
    results.emplace_back(label, execute(one, population, assets, out_dir / label, (fs::path(a.out) / label).string()));
  }
  write_text(out_dir / "sweep.md", sweep_markdown(base, results, a.speeds.empty()));
  std::printf("study: sweep of %zu studies -> %s/sweep.md\n", results.size(), a.out.c_str());
}

// One shard's folder as study-merge reads it: its study.json and, when it has one, its
// population.toml (checked against the hash study.json records).
struct Shard {
  std::string dir;
  StudyDescription study;
  std::optional<std::string> population_toml;
};

Shard read_shard(const std::string& dir) {
  Shard s{dir, {}, {}};
  const std::string json = dir + "/study.json";
  s.study = parse_study_json(read_text_file(json, kMaxSettingsFileBytes, "the study file"), json);
  const std::string pop = dir + "/population.toml";
  std::error_code ec;
  if (fs::exists(pop, ec)) {
    s.population_toml = read_text_file(pop, kMaxSettingsFileBytes, "the population file");
    if (study_population_hash(*s.population_toml) != s.study.population_hash)
      throw InputError(pop, "is not the population its study.json records (population_hash " + s.study.population_hash +
                                "): the file was changed");
  }
  return s;
}

// Whether two shards are of one study: everything study.json records but the shard index.
std::optional<std::string> difference(const StudyDescription& a, const StudyDescription& b) {
  const StudyOptions &x = a.options, &y = b.options;
  if (x.participants != y.participants || x.pathways != y.pathways) return "participants or pathways";
  if (x.seed != y.seed) return "the seed";
  if (x.methods != y.methods) return "the methods";
  if (a.population_hash != b.population_hash) return "the population (population_hash)";
  if (x.deformation_speed_mm_s != y.deformation_speed_mm_s || x.theta != y.theta ||
      x.arm_stiffness_N_mm != y.arm_stiffness_N_mm)
    return "the deformation speed, theta or the arm stiffness";
  if (x.walk != y.walk) return "the walk";
  if (x.shard_count != y.shard_count) return "the shard count";
  return std::nullopt;
}

// Adds the runs of one shard's runs.csv to `runs`, copying the recordings they name into `out`,
// so that the merged runs.csv points at files that exist. A recording must be one that the
// shard's study writes (runs/ and a plain file name, of one of the shard's jobs), once each: a
// runs.csv cell is never a path that could lead out of the folder.
void merge_shard_runs(const Shard& shard, const fs::path& out, std::vector<ReportRun>& runs) {
  const std::string csv = shard.dir + "/runs.csv";
  std::set<std::string> expected;
  for (const StudyJob& j : shard_jobs(shard.study.options)) expected.insert(study_recording_name(j));
  const std::size_t jobs = expected.size();
  for (ReportRun& r : parse_report_runs_csv(read_text_file(csv, kMaxDataFileBytes, "the runs file"), csv)) {
    const auto bad = [&](const std::string& problem) {
      return InputError(csv, "recording '" + r.result.replay.substr(0, 300) + "': " + problem);
    };
    const std::string_view rec = r.result.replay;
    if (!rec.starts_with("runs/")) throw bad("not in the study's runs/ folder");
    if (const auto why = plain_file_name_problem(rec.substr(5))) throw bad("after runs/: " + *why);
    if (r.source != "study" || r.study_seed != static_cast<double>(shard.study.options.seed))
      throw bad("not a run of this simulated study (source and study_seed)");
    if (expected.erase(r.result.replay) == 0)
      throw bad("not a run of shard " + std::to_string(shard.study.options.shard_index) + "/" +
                std::to_string(shard.study.options.shard_count) + " of this study, or listed twice");
    const fs::path from = fs::path(shard.dir) / r.result.replay, to = out / r.result.replay;
    std::error_code ec;
    if (!fs::is_regular_file(fs::symlink_status(from, ec)))
      throw InputError(from.string(), "the recording runs.csv names is missing or not a regular file");
    fs::copy_file(from, to, ec);
    if (ec) throw InputError(to.string(), "cannot copy the recording here: " + ec.message());
    runs.push_back(r);
  }
  if (!expected.empty())
    throw InputError(csv, std::to_string(expected.size()) + " of the shard's " + std::to_string(jobs) +
                              " runs are missing (the first: " + *expected.begin() + ")");
}

// The shards, checked: of one study, each given once, none missing.
std::vector<Shard> read_shards(const std::vector<std::string>& dirs) {
  std::vector<Shard> shards;
  std::vector<bool> seen;
  for (const std::string& d : dirs) {
    Shard s = read_shard(d);
    if (shards.empty()) seen.assign(static_cast<std::size_t>(s.study.options.shard_count), false);
    if (const auto what = shards.empty() ? std::nullopt : difference(s.study, shards.front().study))
      throw InputError(d + "/study.json", "a shard of a different study than " + dirs.front() + " (" + *what + ")");
    const auto i = static_cast<std::size_t>(s.study.options.shard_index);
    if (seen[i]) throw InputError(d, "shard " + std::to_string(i) + " given twice");
    seen[i] = true;
    shards.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      throw InputError("study-merge: shard " + std::to_string(i) + "/" + std::to_string(seen.size()) + " is missing");
  return shards;
}

}  // namespace

void StudyArgs::add_options(CLI::App& c) {
  c.add_option("--participants", study.participants, "Simulated participants")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxStudyParticipants));
  c.add_option("--pathways", study.pathways, "Built-in pathways 1..N")
      ->capture_default_str()
      ->check(CLI::Range(1, kBuiltinPathwayCount));
  c.add_option("--seed", study.seed, "Study seed")->capture_default_str()->check(seed_range());
  c.add_option("--deformation-speed", study.deformation_speed_mm_s, "Control-point speed of the wire's walk, mm/s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, kMaxDeformationSpeedMmS));
  c.add_option("--theta", theta, "Apex angle for DFC3T, DFC3R and DFC6, rad in [0, pi/2] (default 0.4)");
  c.add_option("--arm-stiffness", arm_stiffness,
               "The simulated arm's stiffness: the handle's hand-tool coupling, N/mm (default 0.4)");
  add_walk_option(c, walk, "each pathway's own (persistent:1), for every pathway");
  c.add_flag("--diagnostics", diagnostics,
             "Also run participants 1-3 on pathways 1-3 under UC, UC on a still wire and a near-rigid FC6, for "
             "report.md's \"Diagnostics\" section (27 more runs)");
  c.add_option("--speeds", speeds, "Sweep: one study per deformation speed (mm/s), e.g. --speeds 10,20,40")
      ->delimiter(',')
      ->check(real_range(0.0, kMaxDeformationSpeedMmS, false, false, "mm/s"));
  c.add_option("--theta-sweep", theta_sweep,
               "Sweep: one DFC6 study per apex angle (rad), e.g. --theta-sweep 0,0.2,0.4,0.8")
      ->delimiter(',')
      ->excludes("--speeds");
  c.add_option("--methods", methods, "Methods to run, e.g. --methods UC (default: UC,DFC3T,DFC3R,FC6,DFC6)")
      ->delimiter(',');
  add_population_option(c, population);
  c.add_option("--jobs,-j", study.jobs, "Worker threads (default: all cores)")->check(CLI::Range(0, kMaxStudyJobs));
  c.add_option("--shard", shard, "Run share I of N (I/N, 0-based) for a sweep over several machines");
  c.add_option("--assets", assets, "Assets folder");
  c.add_option("--out", out, "Output folder")->required();
  c.add_flag("--force", force, "Replace an existing, non-empty --out folder (as a whole)");
}

int run(const StudyArgs& a) {
  const StudyOptions s = study_options(a);
  const std::string assets = assets_dir(a.assets);
  const ParticipantPopulation population = population_option(a.population);
  refuse_writing_over_inputs("--out", a.out, {a.population});
  // Built beside --out and renamed into place whole: never a mix of an earlier study and this one.
  OutputFolder out(a.out, a.force);
  if (a.diagnostics && (!a.speeds.empty() || !a.theta_sweep.empty()))
    throw InputError("--diagnostics: for one study, not a sweep (--speeds, --theta-sweep)");
  try {
    if (a.speeds.empty() && a.theta_sweep.empty()) {
      execute(s, population, assets, out.build_path(), a.out, a.diagnostics);
    } else {
      run_sweep(a, s, population, assets, out.build_path());
    }
  } catch (const RecordingCutOff& e) {
    // The writer says its cut-off recording is kept, but the partial folder it is in goes with
    // `out` (nothing half-written): say what remains instead.
    std::error_code ec;
    const bool there = fs::exists(out.path(), ec);
    throw InputError(e.cause() + "; the study stopped there and kept nothing: its partial folder " + out.build_path() +
                     " is removed, and " + (there ? "'" + a.out + "' is as it was" : "no '" + a.out + "' was made"));
  }
  out.commit();
  return 0;
}

void StudyMergeArgs::add_options(CLI::App& c) {
  c.add_option("dirs", dirs, "Shard output folders")->required();
  c.add_option("--out", out, "Output folder")->required();
  c.add_flag("--force", force, "Replace an existing --out folder (as a whole)");
}

int run(const StudyMergeArgs& a) {
  refuse_writing_over_inputs("--out", a.out, a.dirs);
  const std::vector<Shard> shards = read_shards(a.dirs);
  OutputFolder out(a.out, a.force);
  const fs::path dir = out.build_path();
  make_folder(dir / "runs");
  std::vector<ReportRun> runs;
  for (const Shard& s : shards) merge_shard_runs(s, dir, runs);
  StudyDescription whole = shards.front().study;
  whole.options.shard_index = 0;
  whole.options.shard_count = 1;
  write_text(dir / "study.json", study_json(whole));
  for (const Shard& s : shards)
    if (s.population_toml) {
      write_text(dir / "population.toml", *s.population_toml);
      break;
    }
  const std::size_t count = runs.size();
  write_report_files(canonical_runs(std::move(runs)), dir.string(),
                     study_wire_motion(whole.options, study_pathways(whole.options, assets_dir())));
  out.commit();
  std::printf("study-merge: %zu runs from %zu shards -> %s\n", count, a.dirs.size(), a.out.c_str());
  return 0;
}

}  // namespace sh
