#pragma once
/// The subcommands of `steadyhand`. Each lives in its own app/src/cmd_<name>.cpp and registers
/// itself with add_<name>_command(); cli.cpp lists them. A command's run function returns the exit
/// code and throws InputError for bad input (printed as one line, exit 2).
#include "steadyhand/constraints/method.hpp"
#include "steadyhand/engine/session_options.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sh {

struct CommandEntry {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
using CommandList = std::vector<CommandEntry>;

/// Adds --pathway, --method, --seed, --theta, --params, --assets to a command.
void add_session_options(CLI::App* c, SessionOptions& o);

void add_trace_command(CLI::App& app, CommandList& out);
void add_run_command(CLI::App& app, CommandList& out);
void add_study_command(CLI::App& app, CommandList& out);
void add_participant_command(CLI::App& app, CommandList& out);
void add_bench_loop_command(CLI::App& app, CommandList& out);
void add_w5d_emulator_command(CLI::App& app, CommandList& out);
void add_w5d_probe_command(CLI::App& app, CommandList& out);
void add_record_command(CLI::App& app, CommandList& out);
void add_replay_command(CLI::App& app, CommandList& out);
void add_info_command(CLI::App& app, CommandList& out);
void add_export_command(CLI::App& app, CommandList& out);
void add_repair_command(CLI::App& app, CommandList& out);
void add_snapshot_command(CLI::App& app, CommandList& out);
void add_play_command(CLI::App& app, CommandList& out);
void add_bench_render_command(CLI::App& app, CommandList& out);

}  // namespace sh
