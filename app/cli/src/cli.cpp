#include "steadyhand/cli/cli.hpp"

#include "steadyhand/cli/commands.hpp"
#include "steadyhand/base/errors.hpp"

#include <cstdio>
#include <stdexcept>

namespace sh {

int run_cli(int argc, char** argv) {
  CLI::App app{"steadyhand: friction-based haptic active constraints (dynamic frictional constraints, DFC) "
               "as a steady-hand game. Units: mm, N, N*mm, rad, s."};
  app.set_version_flag("--version", std::string("steadyhand ") + STEADYHAND_VERSION);
  app.require_subcommand(1);

  // One line per subcommand; each lives in app/src/cmd_<name>.cpp.
  CommandList commands;
  add_trace_command(app, commands);
  add_run_command(app, commands);
  add_study_command(app, commands);
  add_participant_command(app, commands);
  add_bench_loop_command(app, commands);
  add_w5d_emulator_command(app, commands);
  add_w5d_probe_command(app, commands);
  add_record_command(app, commands);
  add_replay_command(app, commands);
  add_info_command(app, commands);
  add_export_command(app, commands);
  add_repair_command(app, commands);
  add_snapshot_command(app, commands);
  add_play_command(app, commands);
  add_bench_render_command(app, commands);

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
    for (const CommandEntry& c : commands)
      if (c.sub->parsed()) return c.run();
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
