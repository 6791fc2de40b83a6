#include "steadyhand/app/cli.hpp"

#include "steadyhand/app/assets.hpp"
#include "steadyhand/app/run.hpp"
#include "steadyhand/app/trace.hpp"
#include "steadyhand/engine/params_file.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/errors.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace sh {

namespace {

Method method_option(const std::string& s) {
  if (const auto m = parse_method(s)) return *m;
  throw InputError("--method '" + s + "': unknown method (expected one of " + std::string(method_list()) + ")");
}

int cmd_trace(const std::string& method, const std::optional<double>& theta, const std::string& params,
              const std::string& input, const std::string& output) {
  TraceOptions o;
  o.method = method_option(method);
  o.theta = theta;
  o.params_file = params;
  o.input = input;
  o.output = output;
  const TraceSummary s = run_trace(o);
  std::printf("trace: %zu ticks of %s (theta %.3g rad) from %s -> %s\n", s.ticks, std::string(method_name(o.method)).c_str(),
              s.theta, input.c_str(), output.c_str());
  std::printf("trace: peak force %.4g N, peak torque %.4g N*mm, max stored %.4g mJ\n", s.peak_force_N,
              s.peak_torque_Nmm, s.max_stored_mJ);
  std::printf("trace: work delivered to the tool %.6g mJ (%s), dissipated %.6g mJ\n", s.work_mJ,
              s.work_mJ <= 0.0 ? "absorbed: the constraint generated no energy" : "POSITIVE", s.dissipated_mJ);
  return 0;
}

// Options shared by every command that builds a session.
struct SessionOptions {
  std::string pathway = "1";
  std::string method = "DFC6";
  std::uint64_t seed = 1;
  std::optional<double> theta;
  std::string params;
  std::string assets;

  void add_to(CLI::App* c) {
    c->add_option("--pathway,-p", pathway, "Built-in pathway 1..6, or a pathway .toml file")->capture_default_str();
    c->add_option("--method,-m", method, "Constraint method: UC, DFC3T, DFC3R, FC6 or DFC6")->capture_default_str();
    c->add_option("--seed,-s", seed, "Session seed (the wire's walk and the follower's wobble)")->capture_default_str();
    c->add_option("--theta", theta, "Apex angle of the redirection cone in rad, [0, pi/2] (default 0.4)");
    c->add_option("--params", params, "TOML parameters file with a [constraint] table (default: Table I)");
    c->add_option("--assets", assets, "Assets folder (default: $STEADYHAND_ASSETS or the source tree's assets/)");
  }

  SessionConfig build() const {
    SessionConfig c;
    c.method = method_option(method);
    c.seed = seed;
    c.params = params.empty() ? DfcParams{} : load_dfc_params(params);
    if (theta) {
      if (c.method == Method::FC6)
        throw InputError("--theta: FC6 is the frictional constraint with theta = 0 by definition; use DFC6 for another angle");
      c.params.theta = *theta;
      if (std::string e = validation_error(c.params); !e.empty()) throw InputError("--theta: " + e);
    }
    c.pathway = load_pathway_spec(resolve_pathway(pathway, assets_dir(assets)));
    return c;
  }
};

int cmd_run(const SessionOptions& so, const FollowerSettings& fs, double duration, bool json) {
  if (!(duration > 0) || !std::isfinite(duration))
    throw InputError("--duration " + std::to_string(duration) + ": must be a positive number of seconds");
  RunOptions o;
  o.session = so.build();
  o.follower = fs;
  o.duration_s = duration;
  validate(o.follower);
  const RunResult r = run_headless(o);
  if (json) {
    std::printf("%s\n", run_result_json(o, r).c_str());
    return 0;
  }
  const Metrics& m = r.metrics;
  std::printf("run: pathway '%s', %s, seed %llu: %llu ticks, %s\n", o.session.pathway.name.c_str(),
              std::string(method_name(o.session.method)).c_str(), static_cast<unsigned long long>(o.session.seed),
              static_cast<unsigned long long>(r.ticks), phase_name(r.phase));
  std::printf("run: mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
              m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  std::printf("run: final state hash %s\n", hex64(r.final_state_hash).c_str());
  return 0;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"steadyhand: friction-based haptic active constraints (dynamic frictional constraints, DFC) "
               "as a steady-hand game. Units: mm, N, N*mm, rad, s."};
  app.set_version_flag("--version", std::string("steadyhand ") + STEADYHAND_VERSION);
  app.require_subcommand(1);

  // trace
  std::string t_method = "DFC6", t_params, t_input, t_output;
  std::optional<double> t_theta;
  CLI::App* trace = app.add_subcommand(
      "trace", "Run a constraint over a pose trajectory CSV (tool and target pose per 1 ms tick) and write the "
               "wrench and elastic displacements per tick (see dfc-conventions' CSV contract in the README).");
  trace->add_option("--method,-m", t_method, "Constraint method: UC, DFC3T, DFC3R, FC6 or DFC6")->capture_default_str();
  trace->add_option("--theta", t_theta, "Apex angle of the redirection cone in rad, [0, pi/2] (default 0.4; FC6 is 0)");
  trace->add_option("--params", t_params, "TOML parameters file with a [constraint] table (default: Table I)");
  trace->add_option("--input,-i", t_input, "Input CSV: tick,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz")->required();
  trace->add_option("--output,-o", t_output, "Output CSV: tick,fx,fy,fz,mx,my,mz,ztx,zty,ztz,zrx,zry,zrz")->required();

  // run
  SessionOptions r_session;
  FollowerSettings r_follow;
  double r_duration = 60.0;
  bool r_json = false;
  CLI::App* run = app.add_subcommand(
      "run", "Run one session headless, driven by the built-in kinematic path follower (it ignores the "
             "wrench), and print the section IV metrics.");
  r_session.add_to(run);
  run->add_option("--duration,-d", r_duration, "Stop after this much simulated time, s (or at completion)")
      ->capture_default_str();
  run->add_flag("--json", r_json, "Print one JSON object (fixed key order)");
  run->add_option("--follow-speed", r_follow.speed_mm_s, "Follower: progress along the wire, mm/s")->capture_default_str();
  run->add_option("--follow-offset", r_follow.lateral_offset_mm, "Follower: lateral offset, mm")->capture_default_str();
  run->add_option("--follow-lag", r_follow.lag_s, "Follower: lag time constant, s")->capture_default_str();
  run->add_option("--follow-wobble", r_follow.wobble_mm, "Follower: wobble amplitude, mm")->capture_default_str();
  run->add_option("--follow-tilt", r_follow.tilt_rad, "Follower: orientation wobble, rad")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "steadyhand: error: %s (see steadyhand --help)\n", e.what());
    return 2;
  }

  try {
    if (*trace) return cmd_trace(t_method, t_theta, t_params, t_input, t_output);
    if (*run) return cmd_run(r_session, r_follow, r_duration, r_json);
  } catch (const InputError& e) {
    std::fprintf(stderr, "steadyhand: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "steadyhand: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "steadyhand: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace sh
