#pragma once
/// A recording re-simulated on demand to any of its ticks: what a viewer scrubs. It steps on from
/// where it stands; a tick before that re-simulates from the start, as a recording's keyframes
/// hold state hashes, not states. Each keyframe stepped through is checked once, as `replay`
/// checks it. Memory: the session and one chunk of inputs, whatever the file's length.
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace sh {

class ReplayPlayer {
 public:
  /// Opens the recording at `path` and finds how many valid ticks it holds. Throws InputError for
  /// a file that cannot be read, a header that does not check out, a configuration the session
  /// rejects, or a file without a single valid tick.
  explicit ReplayPlayer(std::string path);
  ~ReplayPlayer();
  ReplayPlayer(const ReplayPlayer&) = delete;
  ReplayPlayer& operator=(const ReplayPlayer&) = delete;

  const ReplayHeader& header() const noexcept;
  /// Ticks the file holds (its valid part).
  std::uint64_t ticks() const noexcept { return ticks_; }
  /// Whether the file is complete, and the reader's line when not (replays/reader.hpp).
  bool complete() const noexcept { return complete_; }
  const std::string& tail_message() const noexcept { return tail_message_; }

  /// Steps towards the tick of index `tick` (clamped to ticks() - 1) so that the session's last
  /// output is that tick's; at most `budget` ticks this call (then call again). A tick before the
  /// current one starts again from the first. Returns whether the session now stands at it.
  bool seek(std::uint64_t tick, std::uint64_t budget = kNoTickLimit);
  /// The index of the tick the session stands at (its last output's), or -1 before the first.
  std::int64_t position() const noexcept;

  /// The re-simulated session and the input of its last tick.
  const Session& session() const noexcept { return *session_; }
  const TickInput& last_input() const noexcept { return last_in_; }

  /// Times the session was started again from the first tick to go back.
  std::uint64_t restarts() const noexcept { return restarts_; }
  /// Keyframes compared (each once, however often it is stepped through) and how many differed.
  std::uint64_t hash_checks() const noexcept { return hash_checks_; }
  std::uint64_t mismatches() const noexcept { return mismatches_; }

 private:
  void restart();
  bool next_input(TickInput& in);

  std::string path_;
  std::uint64_t ticks_ = 0;
  bool complete_ = false;
  std::string tail_message_;
  std::unique_ptr<ReplayReader> reader_;
  std::unique_ptr<Session> session_;
  DecodedChunk chunk_;
  std::size_t next_input_ = 0, next_keyframe_ = 0;
  TickInput last_in_;
  std::uint64_t restarts_ = 0, hash_checks_ = 0, mismatches_ = 0;
  std::int64_t checked_up_to_ = -1;  // the last keyframe tick compared
};

}  // namespace sh
