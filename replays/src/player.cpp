#include "steadyhand/replays/player.hpp"

#include "steadyhand/base/errors.hpp"

#include <algorithm>
#include <utility>

namespace sh {

ReplayPlayer::ReplayPlayer(std::string path) : path_(std::move(path)) {
  // The length first, without decoding the chunks: a few reads a chunk.
  ReplayReader scan(ReplaySource::open(path_), path_);
  while (scan.skip()) {
  }
  ticks_ = scan.tail().ticks;
  complete_ = scan.complete();
  tail_message_ = scan.tail_message();
  if (ticks_ == 0)
    throw InputError(path_, "holds no valid tick to play" + (tail_message_.empty() ? "" : ": " + tail_message_));
  restart();
  restarts_ = 0;
}

ReplayPlayer::~ReplayPlayer() = default;

const ReplayHeader& ReplayPlayer::header() const noexcept { return reader_->header(); }

void ReplayPlayer::restart() {
  reader_ = std::make_unique<ReplayReader>(ReplaySource::open(path_), path_);
  try {
    session_ = std::make_unique<Session>(reader_->header().config);
  } catch (const InputError& e) {
    throw InputError(path_, std::string("the recorded configuration is rejected: ") + e.what());
  }
  // Hashes only where a keyframe is compared (state_hash() computes those on demand).
  session_->set_hash_interval(0);
  chunk_ = {};
  next_input_ = next_keyframe_ = 0;
  last_in_ = {};
  ++restarts_;
}

bool ReplayPlayer::next_input(TickInput& in) {
  while (next_input_ == chunk_.inputs.size()) {
    if (!reader_->next(chunk_)) return false;
    next_input_ = next_keyframe_ = 0;
  }
  in = chunk_.inputs[next_input_++];
  return true;
}

std::int64_t ReplayPlayer::position() const noexcept { return static_cast<std::int64_t>(session_->ticks()) - 1; }

bool ReplayPlayer::seek(std::uint64_t tick, std::uint64_t budget) {
  const std::uint64_t want = std::min(tick, ticks_ - 1) + 1;  // ticks stepped
  if (session_->ticks() > want) restart();
  RunLoop loop(*session_);
  for (std::uint64_t n = 0; n < budget && session_->ticks() < want; ++n) {
    if (!next_input(last_in_)) return true;  // the file changed since it was opened: stand where it ends
    const TickOutput& out = loop.step(last_in_);
    if (next_keyframe_ < chunk_.keyframes.size() && chunk_.keyframes[next_keyframe_].tick == out.tick) {
      const Keyframe& kf = chunk_.keyframes[next_keyframe_++];
      if (static_cast<std::int64_t>(out.tick) > checked_up_to_) {
        checked_up_to_ = static_cast<std::int64_t>(out.tick);
        ++hash_checks_;
        if (kf.state_hash != session_->state_hash()) ++mismatches_;
      }
    }
  }
  return session_->ticks() == want;
}

}  // namespace sh
