#pragma once
/// The JSON summary `steadyhand run --json` and `replay --json` print.
#include "steadyhand/engine/headless_run.hpp"

#include <string>

namespace sh {

/// The run's pathway, method, seed, outcome and metrics as indented JSON.
std::string run_result_json(const RunOptions& opt, const RunResult& r);

}  // namespace sh
