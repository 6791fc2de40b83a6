#pragma once
/// The project's three tiers of checks (as Drake has them: input errors, DRAKE_DEMAND, and
/// nothing at all on the hot path):
/// - User input (a file, an option, a setting, a protocol, a recording, a Python argument):
///   InputError, thrown at the edge, one line naming the file, line or byte offset and the
///   problem. Helpers that find a problem without throwing (decoders, validators) return a
///   std::optional<Problem>, which the edge turns into an InputError. The command line prints it
///   as "steadyhand: error: …" with exit code 2; Python raises ValueError.
/// - A broken precondition of the program (a caller's mistake in code that no input can cause):
///   SH_DEMAND(condition, message), which throws ProgramError "FUNCTION: message". It is never
///   reported as the user's mistake: the command line prints "steadyhand: internal error: …" with
///   exit code 70 (EX_SOFTWARE); Python raises RuntimeError.
/// - Invariants on the 1 kHz path: noexcept fault enums (DeviceFault, the watchdog's reasons in
///   devices/haptic) and a zero wrench, never a throw.
/// What the system refuses (no display, no OpenGL context, a library failing) stays a
/// std::runtime_error: "steadyhand: error: …", exit code 1.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sh {

/// `text` with its control characters written as escapes (a line end as \n, a NUL as \x00), so
/// that quoting any user text keeps a message on one line. Other bytes are kept as they are.
std::string one_line(std::string_view text);

/// What a decoder or validator found wrong, without a file name: the edge that knows the file
/// adds it. `offset` is the byte offset of the problem from the start of what the helper was
/// given, when it knows one more precise than that start.
struct Problem {
  std::string message;
  std::optional<std::uint64_t> offset;
};

/// nullopt when all is well, otherwise the (first) problem.
using MaybeProblem = std::optional<Problem>;

/// A problem with user input. what() is one line (the constructors escape control characters, so a
/// quoted user string with a line end in it cannot break it):
///   "FILE:LINE: problem"         (a text file, 1-based line)
///   "FILE: offset N: problem"    (a binary file, bytes from its start)
///   "FILE: problem"              (a whole file)
///   "problem"                    (an option or setting: the problem text names it)
class InputError : public std::runtime_error {
 public:
  /// A problem with no file: `problem` names the option or setting itself ("--theta: …").
  explicit InputError(const std::string& problem)
      : std::runtime_error(one_line(problem)), problem_(one_line(problem)) {}
  /// A problem with the file as a whole: "FILE: problem".
  InputError(std::string file, std::string problem)
      : std::runtime_error(one_line(file + ": " + problem)), file_(std::move(file)), problem_(one_line(problem)) {}
  /// The problem a helper found, in `file`, its offset `base` bytes further: "FILE: offset N: problem".
  InputError(std::string file, std::uint64_t base, const Problem& p)
      : InputError(at_offset(std::move(file), base + p.offset.value_or(0), p.message)) {}

  /// "FILE:LINE: problem".
  static InputError at_line(std::string file, std::uint64_t line, std::string problem) {
    std::string what = file + ":" + std::to_string(line) + ": " + problem;
    return InputError(std::move(what), std::move(file), line, std::nullopt, std::move(problem));
  }
  /// "FILE: offset N: problem".
  static InputError at_offset(std::string file, std::uint64_t offset, std::string problem) {
    std::string what = file + ": offset " + std::to_string(offset) + ": " + problem;
    return InputError(std::move(what), std::move(file), std::nullopt, offset, std::move(problem));
  }

  /// The file ("" for an option or setting).
  const std::string& file() const noexcept { return file_; }
  /// The 1-based line in a text file, when known.
  std::optional<std::uint64_t> line() const noexcept { return line_; }
  /// The byte offset in a binary file, when known.
  std::optional<std::uint64_t> offset() const noexcept { return offset_; }
  /// The problem alone, without the file and place.
  const std::string& problem() const noexcept { return problem_; }

 private:
  InputError(const std::string& what, std::string file, std::optional<std::uint64_t> line,
             std::optional<std::uint64_t> offset, std::string problem)
      : std::runtime_error(one_line(what)),
        file_(std::move(file)),
        line_(line),
        offset_(offset),
        problem_(one_line(problem)) {}

  std::string file_;
  std::optional<std::uint64_t> line_;
  std::optional<std::uint64_t> offset_;
  std::string problem_;
};

/// A broken precondition of the program: a caller's mistake in code, never the user's (no file,
/// option or setting can cause it). what() is "FUNCTION: message", FUNCTION the failing check's
/// function as function_name_of spells it ("HapticThread::HapticThread", "run_in_lockstep").
/// Thrown by SH_DEMAND.
class ProgramError : public std::logic_error {
 public:
  ProgramError(std::string function, const std::string& message, std::string file = {}, std::uint_least32_t line = 0)
      : std::logic_error(one_line(function + ": " + message)),
        function_(std::move(function)),
        file_(std::move(file)),
        line_(line) {}

  /// The function whose precondition broke.
  const std::string& function() const noexcept { return function_; }
  /// The source file and line of the check ("" and 0 when not known).
  const std::string& file() const noexcept { return file_; }
  std::uint_least32_t line() const noexcept { return line_; }

 private:
  std::string function_;
  std::string file_;
  std::uint_least32_t line_;
};

/// The short name of a function from the compiler's full one (__PRETTY_FUNCTION__): without the return type, the
/// parameters, the template arguments and the namespaces, so "sh::RealtimeStatus sh::HapticThread::start()" is
/// "HapticThread::start" and "const sh::SharedWire* sh::{anonymous}::checked_wire(const sh::SessionConfig&)" is
/// "checked_wire". A lambda is named after the function around it.
std::string function_name_of(std::string_view full);

namespace detail {
/// Where a check stands: its function as the compiler spells it (__PRETTY_FUNCTION__), its file
/// and line. (std::source_location would do, but Clang 14 cannot compile libstdc++ 12's.)
struct CheckSite {
  const char* function;
  const char* file;
  std::uint_least32_t line;
};
/// Throws ProgramError naming the function at `where`.
[[noreturn]] void demand_failed(const std::string& message, const CheckSite& where);
}  // namespace detail

}  // namespace sh

/// Checks a precondition of the program (Drake's DRAKE_DEMAND): when `condition` is false, throws
/// sh::ProgramError "FUNCTION: message". `message` (a std::string or a string literal) is
/// evaluated only then. For a caller's mistake in code only: what a user can give is an
/// InputError, and the 1 kHz path reports a fault enum instead.
#define SH_DEMAND(condition, message)                                                                           \
  do {                                                                                                          \
    if (!(condition)) [[unlikely]]                                                                              \
      ::sh::detail::demand_failed((message), ::sh::detail::CheckSite{__PRETTY_FUNCTION__, __FILE__, __LINE__}); \
  } while (false)
