#include "steadyhand/cli/commands.hpp"
#include "steadyhand/cli/run_json.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"

#include <cmath>
#include <cstdio>

namespace sh {

void add_run_command(CLI::App& app, CommandList& out) {
  struct Opts {
    SessionOptions session;
    FollowerSettings follow;
    double duration = 60.0;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "run", "Run one session headless, driven by the built-in kinematic path follower (it ignores the "
             "wrench), and print the section IV metrics.");
  add_session_options(c, o->session);
  c->add_option("--duration,-d", o->duration, "Stop after this much simulated time, s (or at completion)")
      ->capture_default_str();
  c->add_flag("--json", o->json, "Print one JSON object (fixed key order)");
  c->add_option("--follow-speed", o->follow.speed_mm_s, "Follower: progress along the wire, mm/s")->capture_default_str();
  c->add_option("--follow-offset", o->follow.lateral_offset_mm, "Follower: lateral offset, mm")->capture_default_str();
  c->add_option("--follow-lag", o->follow.lag_s, "Follower: lag time constant, s")->capture_default_str();
  c->add_option("--follow-wobble", o->follow.wobble_mm, "Follower: wobble amplitude, mm")->capture_default_str();
  c->add_option("--follow-tilt", o->follow.tilt_rad, "Follower: orientation wobble, rad")->capture_default_str();
  out.push_back({c, [o] {
                   if (!(o->duration > 0) || !std::isfinite(o->duration))
                     throw InputError("--duration " + format_double(o->duration) + ": must be a positive number of seconds");
                   RunOptions r;
                   r.session = o->session.build();
                   r.follower = o->follow;
                   r.duration_s = o->duration;
                   validate(r.follower);
                   const RunResult res = run_headless(r);
                   if (o->json) {
                     std::printf("%s\n", run_result_json(r, res).c_str());
                     return 0;
                   }
                   const Metrics& m = res.metrics;
                   std::printf("run: pathway '%s', %s, seed %llu: %llu ticks, %s\n", r.session.pathway.name.c_str(),
                               std::string(method_name(r.session.method)).c_str(),
                               static_cast<unsigned long long>(r.session.seed),
                               static_cast<unsigned long long>(res.ticks), phase_name(res.phase));
                   std::printf("run: mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
                               m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
                   std::printf("run: final state hash %s\n", hex64(res.final_state_hash).c_str());
                   return 0;
                 }});
}

}  // namespace sh
