#pragma once
/// The project's two error idioms. At the edges (a file, an option, a setting the user gave us):
/// InputError, thrown, one line naming the file, line or byte offset and the problem. Helpers that
/// find a problem without throwing (decoders, validators) return a std::optional<Problem>, which
/// the edge turns into an InputError. On the 1 kHz path: noexcept fault enums (devices/haptic),
/// never these.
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

}  // namespace sh
