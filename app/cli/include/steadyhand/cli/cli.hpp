#pragma once
/// The `steadyhand` command line: every subcommand, its options and its help text.
namespace sh {

/// Runs the program with the given arguments. Returns the exit code: 0 success, 2 bad input or
/// usage (one line on stderr naming the problem), 1 an internal failure.
int run_cli(int argc, char** argv);

}  // namespace sh
