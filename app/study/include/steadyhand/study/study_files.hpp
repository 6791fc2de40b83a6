#pragma once
/// The files a simulated study writes beside its runs, as text: study.json (the study's own
/// description, so that shards can be merged and checked) and a sweep's sweep.md.
#include "steadyhand/study/study.hpp"

#include <string>
#include <utility>
#include <vector>

namespace sh {

/// study.json: the options that define the study (participants, pathways, seed, speed, theta, arm
/// stiffness, the shard), pretty-printed, with a final line end.
std::string study_json(const StudyOptions& o);

/// Reads study_json's form; InputError "NAME: not a study.json (…)" otherwise.
StudyOptions parse_study_json(const std::string& text, const std::string& name);

/// A sweep's comparison (sweep.md): one row per study (`results`: its folder's label, "speed-20" or
/// "theta-0.4", and its rows), one column pair per method of `base`, mean ± sd of each run's
/// separation and contact; `theta`: a sweep of DFC6's apex angle, else of the deformation speed.
std::string sweep_markdown(const StudyOptions& base,
                           const std::vector<std::pair<std::string, std::vector<StudyRow>>>& results, bool theta);

}  // namespace sh
