#pragma once
/// Reading a whole file into memory, the one way every loader does it.
#include <cstddef>
#include <string>
#include <string_view>

namespace sh {

/// Caps for read_text_file: a settings or parameters file, a data file (CSV, JSON), a replay.
inline constexpr std::size_t kMaxSettingsFileBytes = std::size_t{64} << 20;  ///< 64 MiB
inline constexpr std::size_t kMaxDataFileBytes = std::size_t{2} << 30;       ///< 2 GiB

/// The whole of the file at `path`, bytes as they are (binary-safe). `what` names the file in
/// messages ("the settings file", "the replay"). Throws InputError naming the file when it cannot
/// be opened or read ("PATH: cannot open WHAT (reason)"), or when it holds more than max_bytes.
std::string read_text_file(const std::string& path, std::size_t max_bytes, std::string_view what = "the file");

}  // namespace sh
