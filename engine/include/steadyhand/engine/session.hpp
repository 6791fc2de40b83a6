#pragma once
/// The deterministic 1 kHz session step: one function of (configuration, state, input for this
/// tick). No clock, no threads, no I/O, no globals; step() allocates nothing and cannot throw.
/// The haptic thread, replays, the game and the study all drive this one step.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/engine/collision.hpp"
#include "steadyhand/engine/metrics.hpp"
#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/session_types.hpp"
#include "steadyhand/engine/shared_wire.hpp"
#include "steadyhand/engine/sim_handle.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace sh {

/// The pathway spec a session of `config` walks: config.pathway with its walk seed derived from
/// the session seed (Rng::derive(config.seed, pathway.walk.seed)).
PathwaySpec session_pathway_spec(const SessionConfig& config);

class Session {
 public:
  /// Validates the configuration (InputError naming the problem) and
  /// builds the pathway, the constraint and the Bullet world.
  explicit Session(SessionConfig config);

  /// A session on a wire it shares with others (shared_wire.hpp), which must outlive it: its
  /// step() does not walk the wire, whose owner steps it once a tick before the sessions on it.
  /// ProgramError unless the wire is that of config (session_pathway_spec) and has not walked yet.
  Session(SessionConfig config, const SharedWire& wire);

  /// Advances exactly one 1 ms tick: wire walk → target pose → constraint wrench → collision →
  /// rules → metrics. noexcept, allocation-free. On a shared wire the walk is the wire owner's,
  /// who must have stepped the wire once since this session's last tick.
  const TickOutput& step(const TickInput& in) noexcept;

  const SessionConfig& config() const noexcept { return config_; }
  const DfcModel& model() const noexcept { return model_; }
  const Pathway& pathway() const noexcept { return *pathway_; }
  /// Whether this session walks a wire it shares (the shared-wire constructor).
  bool shares_wire() const noexcept { return shared_ != nullptr; }
  const DfcState& constraint_state() const noexcept { return dfc_; }
  const Metrics& metrics() const noexcept { return metrics_; }
  Phase phase() const noexcept { return out_.phase; }
  bool paused() const noexcept { return paused_; }
  /// The simulated handle (meaningful when config().input == HandTarget).
  const HandleState& handle() const noexcept { return handle_; }
  bool finished() const noexcept { return out_.phase == Phase::Completed || out_.phase == Phase::TimedOut; }
  /// Ticks stepped so far.
  std::uint64_t ticks() const noexcept { return ticks_; }
  /// The output of the last tick (all zero before the first).
  const TickOutput& last() const noexcept { return out_; }
  /// Digest of the full simulation state after the last tick (0 before the first): the last
  /// output's when step() computed it, else computed now.
  std::uint64_t state_hash() const noexcept { return last_hashed_ || ticks_ == 0 ? out_.state_hash : compute_hash(); }
  /// The ticks at which step() fills TickOutput::state_hash: 1, every tick (the default); k, the
  /// ticks t with (t + 1) % k == 0, a recording's keyframe ticks (is_keyframe_tick); 0, none. The
  /// digest reads every control point and the whole state, about a sixth of a tick's time, so a
  /// caller that keeps only some hashes (the haptic thread recording, the study, a replay)
  /// computes only those; state_hash() gives any other tick's on demand.
  void set_hash_interval(std::uint32_t interval) noexcept { hash_interval_ = interval; }
  std::uint32_t hash_interval() const noexcept { return hash_interval_; }
  /// Arc length of the last tick's closest point over the pathway's length, [0, 1] (0 before the
  /// first tick or without a closest point). Computed on demand: it sums the whole centreline,
  /// which the tick itself does not (so call it off the 1 kHz path, at the render rate).
  double progress() const noexcept;

 private:
  Session(SessionConfig config, const SharedWire* wire);
  // The stages of step(), in its order.
  void apply_command(const Command& c) noexcept;
  void walk_wire() noexcept;
  Pose move_tool(const Pose& input) noexcept;
  void find_target(const Pose& tool) noexcept;
  void render_constraint(const Pose& tool) noexcept;
  void collide(const Pose& tool) noexcept;
  void apply_rules(const Pose& tool) noexcept;
  void accumulate_metrics(const Pose& tool) noexcept;
  // A tick that renders no wrench (paused, or a faulted input).
  void render_nothing() noexcept;
  // Counts the tick and leaves its hash when due.
  const TickOutput& end_tick() noexcept;
  std::uint64_t compute_hash() const noexcept;
  // The digest step() leaves in the output (0 when this tick is not one to hash).
  std::uint64_t hash_if_due() noexcept;

  SessionConfig config_;
  DfcModel model_;
  // The wire: its own, or a shared one (then own_pathway_ is empty).
  const SharedWire* shared_ = nullptr;
  std::unique_ptr<Pathway> own_pathway_;
  const Pathway* pathway_ = nullptr;
  RingWireCollider collider_;
  std::vector<WireRun> runs_;  // the wire near the ring this tick (preallocated)
  DfcState dfc_;
  Metrics metrics_;
  TickOutput out_;
  std::uint64_t ticks_ = 0;
  std::uint64_t run_start_tick_ = 0;
  HandleState handle_;
  Wrench last_wrench_;
  bool paused_ = false;
  double cos_max_tilt_ = 0.0;  // cos of the rules' thread_max_tilt_rad, once
  std::uint32_t hash_interval_ = 1;
  bool last_hashed_ = false;  // out_.state_hash is the last tick's digest
  Vec3 last_tool_ = Vec3::Zero();
};

}  // namespace sh
