#pragma once
/// `steadyhand run`: one headless session driven by the built-in path follower.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session.hpp"

#include <string>

namespace sh {

struct RunOptions {
  SessionConfig session;
  FollowerSettings follower;
  double duration_s = 60.0;  ///< stop after this much simulated time, or at completion
};

struct RunResult {
  std::uint64_t ticks = 0;
  Phase phase = Phase::Waiting;
  Metrics metrics;
  std::uint64_t final_state_hash = 0;
};

/// Runs the session to completion, time-out or duration_s.
RunResult run_headless(const RunOptions& opt);

/// The JSON object `steadyhand run --json` prints (fixed key order, shortest round-trip numbers).
std::string run_result_json(const RunOptions& opt, const RunResult& r);

/// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

}  // namespace sh
