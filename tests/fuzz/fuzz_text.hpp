#pragma once
// The common body of the text parsers' libFuzzer targets: any bytes give a value or an InputError
// (one line, naming the input), never a crash, a sanitizer report, a hang or another exception.
#include "steadyhand/base/errors.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace sh::fuzz {

/// Calls parse(text) with the input as text; aborts when it throws anything but an InputError, or
/// an InputError whose message does not name the input or spans more than one line.
template <class Parse>
int parse_text(const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const InputError& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz", 0) != 0 || m.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}

}  // namespace sh::fuzz
