#pragma once
/// The one loop that drives a session, whoever asks: the haptic thread (one tick at each
/// deadline), the game's stepped mode, headless play, snapshot, record, bench-render, replay, the
/// experiment's dry run, `participant`, the study and Python. Session::step is called here and
/// nowhere else outside the tests and benchmarks (a CTest checks the object files).
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/run_result.hpp"
#include "steadyhand/engine/session.hpp"

#include <concepts>
#include <cstdint>
#include <limits>

namespace sh {

/// Ticks without a limit.
inline constexpr std::uint64_t kNoTickLimit = std::numeric_limits<std::uint64_t>::max();

/// When RunLoop::run stops, besides its input running out or its observer saying so.
struct RunStop {
  std::uint64_t max_ticks = kNoTickLimit;  ///< once the session has stepped this many ticks in all
  /// Once the session has finished (completed or timed out). A replay steps every recorded tick:
  /// a recording may go on past the end of the run.
  bool at_finish = true;
};

/// The ticks of `duration_s` at the time step `dt`, rounded to the nearest.
std::uint64_t ticks_in(double duration_s, double dt) noexcept;

/// The result of `session` as it stands (no loop timing).
RunResult run_result(const Session& session) noexcept;

/// The seed of the kinematic follower's own randomness in a session seeded `session_seed`: its
/// stream of that seed, the same in `run`, `record`, snapshots and the follower devices.
std::uint64_t follower_seed(std::uint64_t session_seed) noexcept;

class RunLoop {
 public:
  /// Drives `session`, which must outlive the loop.
  explicit RunLoop(Session& session) noexcept : session_(session) {}

  /// One tick with `in`. noexcept, allocation-free: the session's step.
  const TickOutput& step(const TickInput& in) noexcept;

  /// Ticks until `stop` says so, `next` has no input, or `after` says stop; returns the result.
  /// - `next(const Session&, TickInput&) -> bool` fills the input of the next tick, reading the
  ///   session as the last tick left it; false: no more input (the run stops before stepping).
  /// - `after(const TickInput&, const TickOutput&) -> bool` sees every tick; false stops the run.
  template <class Next, class After>
  requires std::invocable<After&, const TickInput&, const TickOutput&> RunResult run(Next&& next, After&& after,
                                                                                     RunStop stop = {}) {
    TickInput in;
    while (!(stop.at_finish && session_.finished()) && session_.ticks() < stop.max_ticks) {
      if (!next(static_cast<const Session&>(session_), in)) break;
      if (!after(static_cast<const TickInput&>(in), step(in))) break;
    }
    return run_result(session_);
  }

  /// run() with nothing to see each tick.
  template <class Next>
  RunResult run(Next&& next, RunStop stop = {}) {
    return run(
        next, [](const TickInput&, const TickOutput&) { return true; }, stop);
  }

  Session& session() noexcept { return session_; }
  const Session& session() const noexcept { return session_; }

 private:
  Session& session_;
};

/// The input source of a run driven by the kinematic follower: next() for RunLoop::run.
class FollowerInput {
 public:
  FollowerInput(const FollowerSettings& settings, std::uint64_t session_seed)
      : follower_(settings, follower_seed(session_seed)) {}
  bool operator()(const Session& session, TickInput& in) noexcept {
    in.pose = follower_.next(session.pathway(), session.model().params.dt);
    return true;
  }

 private:
  PathFollower follower_;
};

}  // namespace sh
