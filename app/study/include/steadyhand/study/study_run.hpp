#pragma once
/// One run of a simulated study: its session configuration, its participant and what it measured.
/// `steadyhand study` (which also records each run) and the Python module's study() share it.
#include "steadyhand/devices/participant.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/study/study.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sh {

/// Everything a study run starts from.
struct StudyRunSetup {
  SessionConfig config;      ///< the session, driven by a hand target
  ParticipantParams params;  ///< the participant, drawn from the population
  std::uint64_t seed = 0;    ///< the participant's own randomness (participant_seed)
};

/// Method names (e.g. {"UC", "DFC6"}) in the paper's order (DFC6C after its five), whatever order
/// they were given in; InputError for an unknown name or one given twice.
std::vector<Method> parse_study_methods(const std::vector<std::string>& names);

/// The built-in pathways 1..o.pathways from `assets` (the folder of assets_dir()).
std::vector<PathwaySpec> study_pathways(const StudyOptions& o, const std::string& assets);

/// Job `j` of study `o`: pathway `specs[j.pathway - 1]` walked at the study's speed, the method,
/// theta and arm stiffness, a seed shared by every method of one (participant, pathway) (a paired
/// design), a 120 s timeout, and participant j.participant of `population`.
StudyRunSetup study_run_setup(const StudyOptions& o, const ParticipantPopulation& population, const StudyJob& j,
                              const std::vector<PathwaySpec>& specs);

/// What a finished run measured (the metrics of runs.csv and the final state hash; `replay` empty).
StudyResult study_result(const Session& session);

}  // namespace sh
