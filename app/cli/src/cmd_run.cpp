// `steadyhand run`: one headless session driven by the kinematic path follower.
#include "steadyhand/cli/cmd_run.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/cli/run_json.hpp"
#include "steadyhand/engine/headless_run.hpp"

#include <cstdio>

namespace sh {

void RunArgs::add_options(CLI::App& c) {
  add_session_options(c, session);
  add_duration_option(c, duration);
  c.add_flag("--json", json, "Print one JSON object (fixed key order)");
  add_follower_options(c, follow);
}

int run(const RunArgs& a) {
  RunOptions r;
  r.session = a.session.build();
  r.follower = a.follow;
  r.duration_s = a.duration;
  validate(r.follower);
  const RunResult res = run_headless(r);
  if (a.json) {
    std::printf("%s\n", run_result_json(r, res).c_str());
    return 0;
  }
  const Metrics& m = res.metrics;
  std::printf("run: pathway '%s', %s, seed %llu: %llu ticks, %s\n", r.session.pathway.name.c_str(),
              std::string(method_name(r.session.method)).c_str(), static_cast<unsigned long long>(r.session.seed),
              static_cast<unsigned long long>(res.ticks), phase_name(res.phase));
  std::printf("run: mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
              m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  std::printf("run: final state hash %s\n", hex64(res.state_hash).c_str());
  return 0;
}

}  // namespace sh
