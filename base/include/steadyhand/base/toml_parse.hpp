#pragma once
/// The preamble of every TOML reader (the constraint parameters, a pathway, the participant
/// population, the game's settings, an experiment protocol): the text checked first (see
/// toml_text.hpp), then parsed by toml++, a syntax error reported at its line. Header-only, so that
/// each reader compiles toml++ with its own build's definitions (STEADYHAND_TOML_DEFINITIONS) and
/// base links no toml++.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/toml_text.hpp"

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace sh {

/// `text` (read from `name`) as a TOML table. A non-ASCII character outside a string or a comment,
/// or a syntax error, throws InputError "NAME:LINE: PREFIXdescription" (line 1 when toml++ gives
/// none; `prefix` as the reader names its syntax errors, e.g. "syntax: ").
inline toml::table parse_toml(std::string_view text, const std::string& name, std::string_view prefix = {}) {
  check_toml_text(text, name);  // before toml++: see toml_text.hpp
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const std::uint64_t line = e.source().begin.line > 0 ? e.source().begin.line : 1;
    throw InputError::at_line(name, line, std::string(prefix) + toml_error_text(e.description()));
  }
}

}  // namespace sh
