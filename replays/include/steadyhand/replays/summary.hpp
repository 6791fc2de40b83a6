#pragma once
/// The run summary of a replay file (format version 2): how well the haptic loop kept time and
/// what the run measured, written as JSON in the summary record before the footer at the close.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/run_result.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sh {

/// What a run measured (the paper's section IV metrics: MetricSummary, kMetricFields' names),
/// written in the footer at the close.
struct RunSummary : MetricSummary {
  std::optional<LoopTimingSummary> timing;
  std::string phase;  ///< "completed", "timed-out", "running", "waiting" (engine Phase names)
  std::uint64_t ticks = 0;
  std::string utc_end;      ///< "YYYY-MM-DDTHH:MM:SSZ"; "" = no wall clock
  bool recomputed = false;  ///< true when `repair` re-simulated the run to get these (a cut-off run)

  bool operator==(const RunSummary&) const = default;
};

/// The summary of a run's result: its phase, ticks, the section IV metrics and the loop's timing
/// when it had one; no utc_end.
RunSummary run_summary(const RunResult& run);

/// The summary as compact JSON with a fixed key order ("timing" null when absent); every double
/// in the shortest form that reads back exactly, so equal summaries give equal bytes.
std::string run_summary_json(const RunSummary& s);

/// Parses run_summary_json's form: every key required, unknown keys rejected, numbers finite, the
/// phase an engine Phase name, utc_end "" or "YYYY-MM-DDTHH:MM:SSZ". nullopt and `out` filled
/// when valid, else the problem (one line, "summary: KEY: …").
MaybeProblem parse_run_summary_json(std::string_view text, RunSummary& out);

}  // namespace sh
