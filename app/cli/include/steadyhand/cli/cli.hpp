#pragma once
/// The `steadyhand` command line: every subcommand, its options and its help text.
#include <cstdio>
#include <exception>

namespace sh {

/// The exit code of a broken precondition of the program (a ProgramError or another
/// std::logic_error): a bug in steadyhand, never the user's mistake. sysexits.h's EX_SOFTWARE.
inline constexpr int kExitInternalError = 70;

/// Runs the program with the given arguments. Returns the exit code: 0 success, 2 bad input or
/// usage (one line on stderr naming the problem), 1 what the system refused (no display, no
/// OpenGL context, a library failing; some commands also give 1 and 3 meanings of their own, see
/// docs/commands.md), kExitInternalError (70) an internal error.
int run_cli(int argc, char** argv);

/// Reports a command's failure `e` on `err` in one line and returns its exit code: an InputError
/// "steadyhand: error: …" 2; a ProgramError or another std::logic_error "steadyhand: internal
/// error: …" kExitInternalError; any other exception "steadyhand: error: …" 1.
int report_failure(const std::exception_ptr& e, std::FILE* err);

}  // namespace sh
