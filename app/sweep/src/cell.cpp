#include "steadyhand/sweep/cell.hpp"

#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/base/utc_time.hpp"
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/replays/writer.hpp"
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/study_files.hpp"
#include "steadyhand/study/study_recorded.hpp"
#include "steadyhand/study/study_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

namespace sh {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& p, std::string_view text) { write_file_atomically(p.string(), text); }

void make_folder(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw InputError(p.string(), "cannot make the folder: " + ec.message());
}

// The failpoints of docs/sweeps.md, for the fault tests: a process stopped midway through a cell,
// as a cancelled batch task or a killed worker would be.
void failpoint_midway(const std::string& out) {
  const char* fp = std::getenv("STEADYHAND_FAILPOINT");
  if (!fp) return;
  const std::string point(fp);
  if (point == "sweep-cell-pause") {
    // Says it is stopped (the test then cancels it), and waits for a signal that ends it.
    write_text(fs::path(out) / ("failpoint-" + std::to_string(::getpid())), "paused midway through a cell\n");
    for (;;) ::pause();
  }
  if (point == "sweep-cell-kill") {
    // Once per sweep folder: the retry of the killed attempt then runs through.
    const std::string fired = (fs::path(out) / "failpoint-fired").string();
    const int fd = ::open(fired.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return;
    ::close(fd);
    std::raise(SIGKILL);
  }
}

// A name no other attempt at the cell uses, on any host: the cell, the host, the PID and a nonce.
std::string attempt_name(const SweepCell& cell, const SweepRunner& runner) {
  std::random_device rd;
  const std::uint64_t nonce = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(nonce));
  return cell.name + "@" + runner.host + "@" + std::to_string(runner.pid) + "@" + hex;
}

std::string cell_json(const SweepPlan& plan, const SweepCell& cell) {
  nlohmann::ordered_json j;
  j["format"] = "steadyhand-sweep-cell";
  j["version"] = 1;
  j["plan"] = plan.name;
  j["plan_hash"] = plan.hash;
  j["cell"] = cell.name;
  j["grid"] = cell.grid;
  nlohmann::ordered_json axes = nlohmann::ordered_json::object();
  for (const auto& [axis, label] : cell.axes) axes[axis] = label;
  j["axes"] = axes;
  j["runs"] = cell.runs;
  return j.dump(2) + "\n";
}

std::string ran_json(const SweepRunner& r, const std::string& started, double seconds) {
  nlohmann::ordered_json j;
  j["host"] = r.host;
  j["pid"] = r.pid;
  j["slurm_job_id"] = r.slurm_job_id.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.slurm_job_id);
  j["slurm_array_task_id"] =
      r.slurm_array_task_id.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.slurm_array_task_id);
  j["worker"] = r.worker.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.worker);
  j["started"] = started;
  j["finished"] = utc_now_iso8601();
  j["seconds"] = std::round(seconds * 1000.0) / 1000.0;
  return j.dump(2) + "\n";
}

void sync_folder(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

SweepRunner sweep_runner_here(std::string worker) {
  const auto env = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v ? v : "");
  };
  SweepRunner r;
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  r.host = host;
  for (char& c : r.host)
    if (c == '@' || c == '/') c = '-';
  r.pid = ::getpid();
  r.slurm_job_id = env("SLURM_ARRAY_JOB_ID").empty() ? env("SLURM_JOB_ID") : env("SLURM_ARRAY_JOB_ID");
  r.slurm_array_task_id = env("SLURM_ARRAY_TASK_ID");
  r.worker = worker.empty() ? env("STEADYHAND_WORKER") : std::move(worker);
  return r;
}

std::string sweep_cell_dir(const std::string& out, const SweepCell& cell) {
  return (fs::path(out) / "cells" / cell.name).string();
}

bool sweep_cell_complete(const std::string& out, const SweepCell& cell) {
  std::error_code ec;
  return fs::is_directory(fs::symlink_status(sweep_cell_dir(out, cell), ec));
}

std::vector<std::size_t> sweep_shard_cells(const SweepPlan& plan, int index, int count) {
  SH_DEMAND(count >= 1 && index >= 0 && index < count, "a shard index in 0..count-1");
  std::vector<std::size_t> order(plan.cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // The longest-processing-time rule: the costliest cell first, to the least loaded shard.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return plan.cells[a].runs > plan.cells[b].runs; });
  std::vector<std::uint64_t> load(static_cast<std::size_t>(count), 0);
  std::vector<std::size_t> mine;
  for (std::size_t c : order) {
    const std::size_t to = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[to] += plan.cells[c].runs;
    if (to == static_cast<std::size_t>(index)) mine.push_back(c);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

bool run_sweep_cell(const SweepPlan& plan, const SweepCell& cell, const std::string& out, const SweepRunner& runner,
                    const std::string& assets, int jobs, const SweepCellProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = utc_now_iso8601();
  StudyOptions o = cell.study;
  o.jobs = jobs;
  const std::vector<PathwaySpec> specs = study_pathways(o, assets);
  std::vector<std::string> names;
  for (const PathwaySpec& p : specs) names.push_back(p.name);
  const ParticipantPopulation population =
      parse_participant_population(cell.population_toml, sweep_cell_dir(out, cell) + "/population.toml");

  const fs::path partial = fs::path(out) / ".partial" / attempt_name(cell, runner);
  make_folder(partial / "runs");
  try {
    bool stopped = false;
    const std::vector<StudyRow> rows =
        run_recorded_study(o, population, specs, partial.string(), [&](std::size_t done, std::size_t total) {
          if (progress.runs) progress.runs(done, total);
          if (!stopped && 2 * done >= total && done < total) {
            stopped = true;
            failpoint_midway(out);
          }
        });
    const std::vector<ReportRun> runs = report_runs_of_study(o, rows, names);
    write_text(partial / "runs.csv", report_runs_csv(runs));
    write_text(partial / "summary.json", report_summary_json(runs));
    write_text(partial / "report.md", report_markdown(runs, study_wire_motion(o, specs)));
    write_text(partial / "study.json", study_json({cell.study, study_population_hash(cell.population_toml)}));
    write_text(partial / "population.toml", cell.population_toml);
    write_text(partial / "cell.json", cell_json(plan, cell));
    write_text(partial / "ran.json",
               ran_json(runner, started, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
    sync_folder(partial / "runs");
    sync_folder(partial);
    // One rename puts the whole cell in place; a cell already there (another attempt finished
    // first) is left as it is.
    const fs::path to = sweep_cell_dir(out, cell);
    if (::rename(partial.c_str(), to.c_str()) != 0) {
      const int err = errno;
      if (err == EEXIST || err == ENOTEMPTY) {
        std::error_code ec;
        fs::remove_all(partial, ec);
        return false;
      }
      throw InputError(to.string(), std::string("cannot put the cell in place: ") + std::strerror(err));
    }
    sync_folder(to.parent_path());
    return true;
  } catch (const RecordingCutOff& e) {
    // The writer says its cut-off recording is kept, but the attempt's folder it is in is removed
    // (a cell is whole or absent): say what remains instead.
    std::error_code ec;
    fs::remove_all(partial, ec);
    throw InputError(e.cause() + "; the cell " + cell.name + " stopped there and kept nothing: its attempt folder " +
                     partial.string() + " is removed (sweep --resume runs the cell again)");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(partial, ec);
    throw;
  }
}

}  // namespace sh
