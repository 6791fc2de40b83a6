#pragma once
/// Loading constraint parameters (Table I) from a TOML file.
#include "steadyhand/constraints/params.hpp"

#include <string>

namespace sh {

/// Reads the [constraint] table of a TOML file over `base`: every key present replaces the
/// default, absent keys keep it. Throws InputError ("FILE:LINE: …") on a syntax error, an unknown
/// table or key, a non-numeric value, or a value out of range.
DfcParams load_dfc_params(const std::string& path, DfcParams base = {});

/// The same from TOML text; `name` is used in messages.
DfcParams parse_dfc_params(const std::string& text, const std::string& name, DfcParams base = {});

}  // namespace sh
