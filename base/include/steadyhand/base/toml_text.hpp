#pragma once
/// A check of TOML text before it reaches toml++. Debian's toml++ 3.3.0 reaches
/// __builtin_unreachable (undefined behaviour) when, between tokens, it tests some non-ASCII
/// characters for whitespace (`is_non_ascii_horizontal_whitespace`, e.g. U+00E9 or U+FEBF where a
/// key or value may start; found by tests/fuzz/fuzz_params_toml). None of steadyhand's TOML files
/// needs a non-ASCII character outside a string or a comment, so every parser refuses one first.
#include <cstddef>
#include <string>
#include <string_view>

namespace sh {

/// The 1-based line of the first non-ASCII byte outside a string ("…", '…', """…""", '''…''')
/// and a comment, or 0 when there is none. noexcept, no allocation.
std::size_t toml_non_ascii_line(std::string_view text) noexcept;

/// Throws InputError "NAME:LINE: a non-ASCII character outside a string or a comment" when
/// toml_non_ascii_line finds one.
void check_toml_text(std::string_view text, const std::string& name);

/// toml++'s description of a syntax error as one line: it quotes the character it saw as it is,
/// so control characters (a line end, a NUL) are written as escapes (\n, \x00).
std::string toml_error_text(std::string_view description);

}  // namespace sh
