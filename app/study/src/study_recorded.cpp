#include "steadyhand/study/study_recorded.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/replays/summary.hpp"
#include "steadyhand/study/study_run.hpp"

#include <filesystem>
#include <memory>

namespace sh {

namespace fs = std::filesystem;

RecordingOptions study_recording_options(const StudyOptions& s, const StudyJob& j, const std::string& path) {
  RecordingOptions ro;
  ro.path = path;
  ro.header.device = "scripted";
  ro.header.device_settings = {{"participant", static_cast<double>(j.participant)},
                               {"study_seed", static_cast<double>(s.seed)}};
  ro.header.program_version = STEADYHAND_VERSION;
  // Who and where in the study; no wall-clock time, so that a seed gives the same bytes.
  ro.header.run.origin = "study";
  ro.header.run.participant_id = "S" + std::to_string(j.participant + 1);
  ro.header.run.block = "test";
  ro.header.run.run_index = j.order + 1;
  ro.header.run.run_count = s.pathways * static_cast<int>(s.methods.size());
  ro.zstd_level = 3;  // many files at once: fast compression
  // A batch run is re-run, not recovered, after a crash: sync once at close, not every chunk.
  ro.sync_chunks = false;
  // Compressed on the run's own thread: a study runs many recordings on every core it is given,
  // and a writer thread each would take a share of a core beside them (1.11 cores for --jobs 1).
  // Chunks are then cut by ticks alone, so a run's file no longer depends on the writer's timing.
  ro.writer_thread = false;
  // The state is hashed only where the file keeps a hash: at the keyframes and after the last tick.
  ro.keyframe_hashes_only = true;
  return ro;
}

std::string study_recording_name(const StudyJob& j) {
  return "runs/p" + std::to_string(j.participant + 1) + "-w" + std::to_string(j.pathway) + "-" +
         std::string(method_name(j.method)) + ".shreplay";
}

double study_group_cost(std::span<const StudyJob> group, const std::vector<PathwaySpec>& specs) {
  const PathwaySpec& p = specs[static_cast<std::size_t>(group.front().pathway - 1)];
  double len = 0.0;
  for (std::size_t i = 1; i < p.points.size(); ++i) len += (p.points[i] - p.points[i - 1]).norm();
  return static_cast<double>(group.size()) * len;
}

namespace {

// The runs of one participant and pathway (one wire: study_run_setup seeds them alike), in
// lockstep on a SharedWire: the wire's walk and sums are computed once a tick for all of them,
// and each run is bit for bit what it is alone (the same loop as run_participant, recorded).
std::vector<StudyResult> run_recorded_group(const StudyOptions& s, const ParticipantPopulation& population,
                                            const std::vector<PathwaySpec>& specs, const fs::path& out_dir,
                                            std::span<const StudyJob> jobs) {
  std::vector<StudyRunSetup> setups;
  for (const StudyJob& j : jobs) setups.push_back(study_run_setup(s, population, j, specs));
  StudyWireGroup group(setups);
  std::vector<std::unique_ptr<RecordingWriter>> writers;
  std::vector<StudyResult> results(jobs.size());
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    results[k].replay = study_recording_name(jobs[k]);
    const RecordingOptions ro = study_recording_options(s, jobs[k], (out_dir / results[k].replay).string());
    group.session(k).set_hash_interval(ro.header.keyframe_interval);
    writers.push_back(std::make_unique<RecordingWriter>(setups[k].config, ro));
    paths.push_back(ro.path);
  }
  group.run([&](std::size_t k, const TickOutput& out) {
    RecordingWriter& w = *writers[k];
    if (!w.push_waiting(make_tick_record(group.participant(k).input(), out))) {
      w.close();  // throws the writer's error (a full disk?) and what it kept
      throw InputError(paths[k] + ": recording failed");
    }
    if (!group.participant(k).finished()) return;
    // Its last tick, before the wire walks on: the state hash is this tick's.
    const RunResult run = group.participant(k).result();
    w.close(run_summary(run), run.state_hash);
    const std::string rel = results[k].replay;
    results[k] = study_result(group.session(k));
    results[k].replay = rel;
  });
  return results;
}

}  // namespace

std::vector<StudyRow> run_recorded_study(const StudyOptions& s, const ParticipantPopulation& population,
                                         const std::vector<PathwaySpec>& specs, const std::string& out_dir,
                                         const std::function<void(std::size_t, std::size_t)>& progress) {
  return run_study_groups(
      s, [&](std::span<const StudyJob> jobs) { return run_recorded_group(s, population, specs, out_dir, jobs); },
      progress, [&](std::span<const StudyJob> g) { return study_group_cost(g, specs); });
}

}  // namespace sh
