#include "steadyhand/cli/cli.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace sh {

namespace {

using BoundRun = std::function<int()>;

// One subcommand, in the manner of ninja's kTools[]: its name and description for --help, and
// how its options are added (`add` returns the command's run() bound to the parsed values).
struct Subcommand {
  const char* name;
  const char* description;
  BoundRun (*add)(CLI::App& sub);
};

template <class Args>
BoundRun add(CLI::App& sub) {
  auto args = std::make_shared<Args>();
  args->add_options(sub);
  return [args] { return run(*args); };
}

// Every subcommand, once; each one's arguments and run() are in app/cli/src/cmd_<name>.cpp.
const Subcommand kCommands[] = {
    {"trace",
     "Run a constraint over a pose trajectory CSV (tool and target pose per 1 ms tick) and write the wrench and "
     "elastic displacements per tick (CSV contract: see README, File formats).",
     add<TraceArgs>},
    {"run",
     "Run one session headless, driven by the built-in kinematic path follower (it ignores the wrench), and print "
     "the section IV metrics.",
     add<RunArgs>},
    {"study",
     "Re-run the paper's experiment with simulated participants: participants x pathways x the five methods, in a "
     "randomised order per participant, in parallel; writes runs.csv, summary.json, report.md, separation.png and "
     "contact.png.",
     add<StudyArgs>},
    {"study-merge",
     "Combine the output folders of `study --shard I/N` runs into the files one machine would have written.",
     add<StudyMergeArgs>},
    {"sweep",
     "Run a sweep plan (assets/sweeps/*.toml): a grid of simulated studies, one cell each, into one folder, each "
     "cell written whole; locally over --jobs, one --shard I/N of it (a Slurm array task), or one --cell; "
     "--resume completes it.",
     add<SweepArgs>},
    {"sweep-report",
     "Merge a sweep folder's cells into one table (sweep.csv, the axes beside runs.csv's columns), a report with "
     "per-grid tables, per-axis plots and, for a power plan, the power table; the same bytes however it was split.",
     add<SweepReportArgs>},
    {"experiment",
     "Run one participant's session of a protocol (instructions, training, the test runs in the drawn order, "
     "breaks) in the game window on any device, recorded into OUT/<protocol>/<participant>/ with a manifest; "
     "--resume continues after a crash; --dry-run runs it with the scripted participant and no window.",
     add<ExperimentArgs>},
    {"study-report",
     "Build runs.csv, summary.json, report.md and the box plots from any recordings: experiment sessions, a "
     "study's runs/, or a mix (--verify re-simulates every run and checks its hashes).",
     add<StudyReportArgs>},
    {"participant",
     "Run one session headless with participant I of the default scripted-participant population (it steers the "
     "simulated handle and reacts to the constraint), and print the section IV metrics.",
     add<ParticipantArgs>},
    {"pathway",
     "Describe a pathway file (built-in 1..6 or a .toml): its control points, length and walk, and how its wire "
     "moves walking alone for --seconds, with no participant: the centreline's net lateral speed over 0.1, 0.3 "
     "and 1 s beside its instantaneous lateral speed.",
     add<PathwayArgs>},
    {"bench-loop",
     "Run the 1 kHz haptic thread against a device for a while and print its timing statistics (period, lateness, "
     "compute time, missed deadlines, scheduling obtained).",
     add<BenchLoopArgs>},
    {"w5d-emulator",
     "Emulate an Entact W5D on UDP: its protocol, a simulated handle (a scripted hand moves it, the received force "
     "pushes it) and injected faults. Stops on Ctrl-C/SIGTERM or after --seconds.",
     add<W5dEmulatorArgs>},
    {"w5d-probe",
     "Connect to a W5D (discovery when no --w5d-address), home it, enable force control, run the DATA_FC/DATA "
     "exchange at 1 kHz with zero force and print round-trip statistics.",
     add<W5dProbeArgs>},
    {"record",
     "Run one session headless and record it to a replay file (replays/FORMAT.md), written crash-safely as "
     "FILE.partial and renamed to FILE when complete.",
     add<RecordArgs>},
    {"replay",
     "Re-simulate a recording headless and check every recorded state hash (exit 0 only when none differs; 1 when "
     "one does; 2 for a bad or cut-off file, after replaying what is there). With --method, the counterfactual: "
     "the same recorded inputs through another method.",
     add<ReplayArgs>},
    {"info",
     "Show a replay file's header, duration, size and chunks (exit 2 when it is cut off or damaged, after showing "
     "what is valid).",
     add<InfoArgs>},
    {"export",
     "Re-simulate a recording and write its per-tick columns (those of Python's Recording.replay()) as CSV (one "
     "row a tick) and/or HDF5 (one dataset a column): time (s), tool and target pose (mm, unit quaternion "
     "w,x,y,z), wrench (N, N*mm), separation (mm), contact (0/1), power (mW), the elastic displacements z "
     "(mm, rad), the energy ledger (mJ), progress, phase, state hash and, for a hand-target session, the hand "
     "target. Written atomically; a cut-off file exports its valid part and exits 2.",
     add<ExportArgs>},
    {"repair",
     "Write a cut-off or damaged replay file (e.g. a FILE.partial left by a crash) as a valid file: its header, "
     "every valid chunk and a footer, to FILE.repaired (or --out), leaving FILE untouched. --in-place replaces FILE "
     "(kept as FILE.orig) only when no intact chunk is lost. Exit 2 when nothing could be kept.",
     add<RepairArgs>},
    {"snapshot",
     "Render one frame of a session off-screen (OSMesa, no display needed) to a PNG: the session is stepped --tick "
     "ticks with the built-in path follower as input.",
     add<SnapshotArgs>},
    {"play",
     "Play the steady-hand game in a window (menu, countdown, run, results) with any input device, every run "
     "recorded. Settings come from --settings (default: assets/game.toml); options given here override them. "
     "Without a display it says so and runs the headless demo: the scripted participant plays one round, the run "
     "is recorded, a PNG snapshot is written and the metrics are printed.",
     add<PlayArgs>},
    {"bench-render",
     "Measure the renderer's frame rate: off-screen (OSMesa) with read-back, and with --window in an SDL window "
     "(e.g. under xvfb-run). Prints medians.",
     add<BenchRenderArgs>},
};

// Parses the arguments; returns the exit code of --help, --version or a usage error, or -1 to go on.
int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ValidationError& e) {
    // A value out of range: the message names the option and the value.
    std::fprintf(stderr, "steadyhand: error: %s\n", e.what());
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "steadyhand: error: %s (see steadyhand --help)\n", e.what());
    return 2;
  }
  return -1;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{
      "steadyhand: friction-based haptic active constraints (dynamic frictional constraints, DFC) "
      "as a steady-hand game. Units: mm, N, N*mm, rad, s."};
  app.set_version_flag("--version", std::string("steadyhand ") + STEADYHAND_VERSION);
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, BoundRun>> commands;
  for (const Subcommand& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    commands.emplace_back(sub, c.add(*sub));
  }
  if (const int code = parse(app, argc, argv); code >= 0) return code;

  try {
    for (const auto& [sub, run_command] : commands)
      if (sub->parsed()) return run_command();
  } catch (...) {
    return report_failure(std::current_exception(), stderr);
  }
  return 0;
}

int report_failure(const std::exception_ptr& e, std::FILE* err) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    // The user's mistake: the line names the file, line or option.
    std::fprintf(err, "steadyhand: error: %s\n", x.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& x) {
    // A path the file system refused (a loop of links, a file where a folder must be, a name too
    // long) that no check before caught: still the user's to fix, so named in one line.
    std::string where = "'" + x.path1().string() + "'";
    if (!x.path2().empty()) where += " and '" + x.path2().string() + "'";
    std::fprintf(err, "steadyhand: error: %s: %s\n", where.c_str(), x.code().message().c_str());
    return 2;
  } catch (const std::logic_error& x) {
    // A broken precondition (SH_DEMAND's ProgramError, or the standard library's): a bug.
    std::fprintf(err, "steadyhand: internal error: %s (a bug in steadyhand, not in its input)\n", x.what());
    return kExitInternalError;
  } catch (const std::exception& x) {
    // What the system refused: no display, no OpenGL context, a library, memory.
    std::fprintf(err, "steadyhand: error: %s\n", x.what());
    return 1;
  } catch (...) {
    std::fprintf(err, "steadyhand: internal error: an unknown exception (a bug in steadyhand, not in its input)\n");
    return kExitInternalError;
  }
}

}  // namespace sh
