#pragma once
/// One headless session driven by the built-in path follower (`steadyhand run`, the headless demo).
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/run_result.hpp"
#include "steadyhand/engine/session_types.hpp"

namespace sh {

struct RunOptions {
  SessionConfig session;
  FollowerSettings follower;
  double duration_s = 60.0;  ///< stop after this much simulated time, or at completion
};

/// Runs the session to completion, time-out or duration_s (RunLoop with the follower's input).
RunResult run_headless(const RunOptions& opt);

}  // namespace sh
