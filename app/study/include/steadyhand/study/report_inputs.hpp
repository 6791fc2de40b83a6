#pragma once
/// The runs of any set of recordings as the study report reads them: every recording under the
/// inputs (folders searched recursively), each one's status (a session's manifest is the
/// authority in its folder, else the file's own tail and summary), its metrics (the footer's
/// summary, or a re-simulation), and the sessions' answers joined to their runs. One
/// implementation: `steadyhand study-report` and Python's `load_experiment` call this.
#include "steadyhand/engine/session_types.hpp"
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/report_answers.hpp"

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace sh {

/// What read_report_inputs found.
struct ReportInputs {
  std::vector<ReportRun> runs;  ///< canonical order (canonical_runs)
  /// Each run's recorded configuration, by its `result.replay`.
  std::map<std::string, SessionConfig> configs;
  std::vector<ExcludedFile> excluded;  ///< files that gave no run, with why
  std::vector<ReportAnswer> answers;   ///< the sessions' answers.jsonl, joined to their runs
  std::size_t recordings = 0;          ///< recordings found (runs and excluded ones)
};

/// How to read the inputs.
struct ReportInputOptions {
  /// Each run's `result.replay` is its recording's path relative to this folder ("" = absolute).
  std::string relative_to;
  bool verify = false;  ///< re-simulate every run and check its hashes and summary
  int jobs = 0;         ///< worker threads for re-simulations (0 = all cores)
  /// Called with each --verify difference (one line naming the recording) before the InputError.
  std::function<void(const std::string&)> on_difference;
};

/// Reads `inputs` (recordings, or folders searched for them). InputError for an input that does
/// not exist or is not a recording, no recording at all, an unreadable answers file, two valid
/// runs of one cell, or (verify) a recording that does not re-simulate to its hashes.
ReportInputs read_report_inputs(const std::vector<std::string>& inputs, const ReportInputOptions& options);

}  // namespace sh
