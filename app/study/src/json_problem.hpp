#pragma once
// A JSON file's parse error as this program words a bad text file: "FILE:LINE: column C: problem"
// (nlohmann's own text, "[json.exception.parse_error.101] parse error at line 2, column 1: ...",
// names neither the file nor this program's words). Other JSON errors lose the bracketed tag.
#include "steadyhand/base/errors.hpp"

#include <nlohmann/json.hpp>

#include <regex>
#include <string>

namespace sh {

/// `file`'s JSON error `e`, `what` the file it should have been ("not a valid manifest").
inline InputError json_file_error(const std::string& file, const nlohmann::json::exception& e,
                                  const std::string& what) {
  const std::string text = e.what();
  std::smatch m;
  if (std::regex_search(text, m, std::regex(R"(parse error at line (\d+), column (\d+): (.*))")))
    return InputError::at_line(file, std::stoull(m[1].str()),
                               "column " + m[2].str() + ": " + what + ": not valid JSON (" + m[3].str() + ")");
  const std::string bare = std::regex_replace(text, std::regex(R"(^\[json\.exception\.[a-z_]+\.\d+\] )"), "");
  return InputError(file, what + " (" + bare + ")");
}

}  // namespace sh
