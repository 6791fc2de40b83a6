#pragma once
/// Re-simulating a replay file: builds the Session from the recorded configuration, feeds it the
/// recorded inputs tick by tick and compares the state at every keyframe with the recorded one.
#include "steadyhand/engine/run_result.hpp"
#include "steadyhand/replays/reader.hpp"

#include <functional>
#include <optional>
#include <string>

namespace sh {

struct ReplayOptions {
  /// Counterfactual: the same recorded inputs through another method. Hashes are not checked
  /// (the state differs by design).
  std::optional<Method> method;
  /// Stop after this many ticks (the whole recording when unset).
  std::optional<std::uint64_t> until;
  /// Called after every chunk with (bytes read so far, file size), e.g. for a progress bar.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  /// Called after every stepped tick (export); may be empty.
  std::function<void(const TickInput&, const TickOutput&)> on_tick;
  /// Called after every stepped tick with the session itself (rendering); may be empty.
  std::function<void(const Session&, const TickOutput&)> on_step;
};

/// The first keyframe whose recorded state differs from the re-simulated one.
struct ReplayDivergence {
  std::uint64_t tick = 0;                   ///< the keyframe's tick: the divergence is in (last_match, tick]
  std::optional<std::uint64_t> last_match;  ///< the last keyframe tick that matched
  std::uint64_t recorded_hash = 0;
  std::uint64_t replayed_hash = 0;
  std::string what;                ///< which readable parts differ, with both values
  std::uint64_t chunk_offset = 0;  ///< of the 40-byte header of the chunk holding the keyframe
  std::uint32_t chunk_index = 0;   ///< that chunk's index (0-based)
};

struct ReplayOutcome {
  ReplayHeader header;
  /// The configuration simulated (the header's, with the method replaced when counterfactual).
  SessionConfig config;
  bool counterfactual = false;
  /// The re-simulated run at its end.
  RunResult run;
  /// Keyframes compared, and how many of them differed.
  std::uint64_t hash_checks = 0;
  std::uint64_t mismatches = 0;
  std::optional<ReplayDivergence> divergence;
  /// Where the valid data ended and whether the file was complete.
  ReplayTail tail;
  bool complete = false;
  /// "" for a complete file, else ReplayReader::tail_message().
  std::string tail_message;
  /// Ticks the file holds (the valid prefix), even when `until` stopped earlier.
  std::uint64_t recorded_ticks = 0;
  /// Version 2: the summary the file was closed with (ReplayReader::summary()).
  std::optional<RunSummary> summary;
  /// How that summary differs from the re-simulated run's (run_summary_difference): "" when they
  /// agree, or when they were not compared (no summary, a counterfactual, an incomplete file, or
  /// `until` before its end).
  std::string summary_difference;
};

/// Replays `bytes` (named `name` in messages). Throws InputError for a header that does not check
/// out or a configuration the Session rejects; a bad chunk ends the replay there (see tail).
ReplayOutcome replay_session(std::string_view bytes, const std::string& name, const ReplayOptions& opt = {});
/// The same, reading from `source` one chunk at a time (ReplaySource::open(path) for a file:
/// memory bounded by one chunk whatever the file's size).
ReplayOutcome replay_session(ReplaySource source, const std::string& name, const ReplayOptions& opt = {});

}  // namespace sh
