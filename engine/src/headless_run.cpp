#include "steadyhand/engine/headless_run.hpp"

#include "steadyhand/engine/run_loop.hpp"

namespace sh {

RunResult run_headless(const RunOptions& opt) {
  Session session(opt.session);
  RunLoop loop(session);
  return loop.run(FollowerInput(opt.follower, opt.session.seed),
                  {.max_ticks = ticks_in(opt.duration_s, session.model().params.dt)});
}

}  // namespace sh
