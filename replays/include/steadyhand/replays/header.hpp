#pragma once
/// The configuration block of a replay file: everything needed to re-simulate the session
/// (the full SessionConfig), plus what recorded it. Stored as JSON (exact round trip of every
/// double) right after the fixed header; see replays/FORMAT.md for the keys.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sh {

struct ReplayHeader {
  SessionConfig config;
  /// What produced the inputs: "follower", "handle-follower", "scripted", a device name…
  std::string device;
  /// The device's settings, for information only (the inputs are recorded, so replay needs none).
  std::vector<std::pair<std::string, double>> device_settings;
  /// The program that recorded it, e.g. "0.1.0".
  std::string program_version;
  /// Keyframe spacing the writer used, ticks.
  std::uint32_t keyframe_interval = 100;
  /// Most ticks per chunk the writer used.
  std::uint32_t ticks_per_chunk = 1000;
};

/// The configuration JSON (compact, fixed key order).
std::string replay_header_json(const ReplayHeader& h);

/// Parses the configuration JSON. Every key is required, unknown keys are rejected, and the
/// session configuration must be one Session accepts. Returns nullopt and fills `out` when valid,
/// else the problem (one line, without the file name).
MaybeProblem parse_replay_header_json(std::string_view text, ReplayHeader& out);

}  // namespace sh
