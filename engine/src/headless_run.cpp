#include "steadyhand/engine/headless_run.hpp"

#include "steadyhand/engine/rng.hpp"

#include <cmath>
#include <cstdio>

namespace sh {

RunResult run_headless(const RunOptions& opt) {
  Session session(opt.session);
  // The follower's randomness is its own stream of the session seed.
  PathFollower follower(opt.follower, Rng::derive(opt.session.seed, 0xf0110e5ULL));
  const double dt = session.model().params.dt;
  const auto max_ticks = static_cast<std::uint64_t>(std::llround(opt.duration_s / dt));
  TickInput in;
  while (session.ticks() < max_ticks && !session.finished()) {
    in.pose = follower.next(session.pathway(), dt);
    session.step(in);
  }
  return {session.ticks(), session.phase(), session.metrics(), session.state_hash()};
}

}  // namespace sh
