#pragma once
/// Reading a whole file into memory, the one way every loader does it.
#include <cstddef>
#include <string>
#include <string_view>

namespace sh {

/// The cap on a settings file (every TOML input: parameters, pathway, game settings, protocol,
/// manifest, population), 1 MiB. It is also a recording's cap on its configuration
/// (kReplayMaxConfigBytes), which embeds the same settings: one limit for both.
inline constexpr std::size_t kMaxSettingsFileBytes = std::size_t{1} << 20;
/// The cap on a data file (the `trace -i` CSV, a study's runs.csv and study.json), 64 MiB: 300,000
/// trace rows of full-precision numbers (5 minutes at 1 kHz, longer than any run) up to 2 million
/// of the shortest ones. `trace` holds about 400 bytes per row (the row, its poses, its output
/// line): measured, 32 MiB of full-precision rows peak at 97 MB, 32 MiB of the shortest rows at
/// 312 MB, so an accepted file stays under about 650 MB and a refused stream under about 130 MB.
inline constexpr std::size_t kMaxDataFileBytes = std::size_t{64} << 20;

/// The whole of the file at `path`, bytes as they are (binary-safe). `what` names the file in
/// messages ("the settings file", "the replay"). Throws InputError naming the file when it cannot
/// be opened or read ("PATH: cannot open WHAT (reason)"), or when it holds more than max_bytes.
std::string read_text_file(const std::string& path, std::size_t max_bytes, std::string_view what = "the file");

}  // namespace sh
