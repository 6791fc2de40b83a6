#include "steadyhand/devices/participant_run.hpp"

#include "steadyhand/engine/rng.hpp"

namespace sh {

std::uint64_t participant_seed(std::uint64_t seed, std::uint64_t index) noexcept {
  return Rng::derive(Rng::derive(seed, 0x9a871c1a47ULL), index);
}

ParticipantRunResult run_participant(SessionConfig config, const ParticipantParams& params, std::uint64_t seed) {
  config.input = InputKind::HandTarget;
  Session session(std::move(config));
  const double dt = session.model().params.dt;
  ScriptedParticipant participant(params, seed, dt);
  TickInput in;
  while (!session.finished()) {
    in.pose = participant.next(session, dt);
    session.step(in);
  }
  return {session.ticks(), session.phase(), session.metrics(), session.state_hash()};
}

}  // namespace sh
