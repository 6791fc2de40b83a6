#pragma once
/// One headless session driven by the built-in path follower (`steadyhand run`, the headless demo).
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

}  // namespace sh
