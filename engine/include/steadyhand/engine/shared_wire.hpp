#pragma once
/// One walking wire under several sessions.
///
/// A wire's walk depends on its pathway spec and the session seed alone, never on the tool. The
/// runs of a paired design (a study's methods for one participant and pathway: one spec, one seed)
/// therefore see the same wire tick for tick. On a SharedWire they step in lockstep, and what
/// depends on the wire alone is computed once a tick for all of them: the walk, the spline's
/// pieces, every sample some session or participant asks for, and the whole wire's arc lengths.
///
/// Each tick, in this order: every session's input is made (a participant reads the wire as the
/// last tick left it), the wire steps once, then every session on it steps. A session on a
/// shared wire gives, tick for tick, the outputs and state hashes it gives alone
/// (tests/engine/test_shared_wire.cpp), except across a pause: a paused session's own wire stops,
/// a shared one walks on with the others. Its TickWork::samples counts the wire's samples this
/// tick, whichever session asked for them.
#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

#include <cstdint>

namespace sh {

struct SessionConfig;

class SharedWire {
 public:
  /// The wire of a session of `config`: its pathway spec, walked with the seed that session
  /// derives (Session). Throws InputError for an invalid spec.
  explicit SharedWire(const SessionConfig& config);

  /// Walks the wire one tick of dt seconds (once a tick, before the sessions on it step).
  /// No allocation.
  void step(double dt) noexcept;

  /// The wire, as the last step left it.
  const Pathway& pathway() const noexcept { return pathway_; }
  /// Ticks walked so far.
  std::uint64_t ticks() const noexcept { return ticks_; }

 private:
  Pathway pathway_;
  std::uint64_t ticks_ = 0;
};

}  // namespace sh
