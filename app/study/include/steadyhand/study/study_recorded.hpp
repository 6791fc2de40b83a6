#pragma once
/// `steadyhand study`'s runs: every run of the study (or of its shard) recorded to a replay file
/// beside runs.csv, the wire groups run in lockstep, the longest first.
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/replays/writer.hpp"
#include "steadyhand/study/study.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace sh {

/// A study run's recording: the scripted participant's header (who and where in the study, no
/// wall-clock time, so that a seed gives the same bytes), written to `path`; fast compression,
/// one sync at the close, keyframe hashes only.
RecordingOptions study_recording_options(const StudyOptions& s, const StudyJob& j, const std::string& path);

/// The recording of job `j`, relative to the study's folder: runs/p<P>-w<W>-<METHOD>.shreplay.
std::string study_recording_name(const StudyJob& j);

/// A wire group's cost for the schedule: its runs times its pathway's rest length, mm (a run's
/// time grows with the wire's length).
double study_group_cost(std::span<const StudyJob> group, const std::vector<PathwaySpec>& specs);

/// Runs this shard's jobs of `s` on the pathways `specs`, each recorded under `out_dir` (its runs/
/// folder must exist), and returns the rows in canonical order; `progress(done, total)` after each
/// group. InputError when a recording fails (a full disk?), with what the writer kept.
std::vector<StudyRow> run_recorded_study(const StudyOptions& s, const ParticipantPopulation& population,
                                         const std::vector<PathwaySpec>& specs, const std::string& out_dir,
                                         const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace sh
