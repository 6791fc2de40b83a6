#include "steadyhand/app/cli.hpp"

#include "steadyhand/app/trace.hpp"
#include "steadyhand/engine/errors.hpp"

#include <CLI/CLI.hpp>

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
