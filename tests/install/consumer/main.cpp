// Builds a session on pathway 1 from the installed assets, runs it headless for 0.1 s, and takes
// one step of the constraint: the installed headers and libraries are enough to do both.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/engine/session_options.hpp"

#include <cstdio>

int main() {
  sh::SessionOptions session;
  session.assets = CONSUMER_ASSETS_DIR;
  sh::RunOptions run;
  run.session = session.build();
  run.duration_s = 0.1;
  const sh::RunResult r = sh::run_headless(run);
  std::printf("%llu ticks, state hash %016llx\n", static_cast<unsigned long long>(r.ticks),
              static_cast<unsigned long long>(r.state_hash));
  // The tool moving away from its target along +x: the constraint pushes it back (force −x).
  const sh::DfcModel model = sh::DfcModel::make(sh::Method::DFC6);
  sh::DfcState state;
  sh::Pose tool, target;
  tool.p = sh::Vec3(1.0, 0.0, 0.0);
  sh::dfc_step(model, state, tool, target);
  tool.p = sh::Vec3(2.0, 0.0, 0.0);
  const sh::DfcOutput out = sh::dfc_step(model, state, tool, target);
  std::printf("force x %.3f N\n", out.wrench.force.x());
  return r.ticks > 0 && out.wrench.force.x() < 0.0 ? 0 : 1;
}
