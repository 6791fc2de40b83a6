#pragma once
/// The deterministic 1 kHz session step: one function of (configuration, state, input for this
/// tick). No clock, no threads, no I/O, no globals; step() allocates nothing and cannot throw.
/// The haptic thread, replays, the game and the study all drive this one step.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/engine/collision.hpp"
#include "steadyhand/engine/collision_settings.hpp"
#include "steadyhand/engine/metrics.hpp"
#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/shared_wire.hpp"
#include "steadyhand/engine/sim_handle.hpp"
#include "steadyhand/engine/tick_work.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace sh {

/// The rules of the steady-hand game.
struct RulesSettings {
  /// The run starts when the ring is threaded on the wire within this arc length of the start, mm.
  double start_zone_mm = 20.0;
  /// The run completes when the threaded ring is within this arc length of the far end, mm.
  double finish_zone_mm = 5.0;
  /// "Threaded": the ring's centre within its inner radius of the centreline and its axis within
  /// this angle of the tangent (either sign), rad.
  double thread_max_tilt_rad = 1.0;
  /// A session that has not completed by this time (from tick 0) ends as timed out, s.
  double timeout_s = 180.0;
};

/// What the per-tick input pose means.
enum class InputKind : std::uint8_t {
  ToolPose = 0,    ///< the tool pose a real device (W5D) measured, or a kinematic follower
  HandTarget = 1,  ///< the user's hand target driving the simulated handle (mouse, gamepad, scripted)
};

/// "tool-pose" or "hand-target".
const char* input_kind_name(InputKind k) noexcept;

/// Everything that defines a session apart from its inputs. Constant while it runs.
struct SessionConfig {
  PathwaySpec pathway;
  /// The session seed: the walk of the pathway uses Rng::derive(seed, pathway.walk.seed).
  std::uint64_t seed = 1;
  Method method = Method::DFC6;
  DfcParams params;
  CollisionSettings collision;
  RulesSettings rules;
  InputKind input = InputKind::ToolPose;
  /// The simulated handle, used when input == HandTarget.
  HandleSettings handle;
};

/// A command from the game loop, applied at the start of the tick that carries it (so that a
/// recording replays it at the same tick).
enum class CommandKind : std::uint8_t {
  None = 0,
  Pause = 1,      ///< freeze the simulation and render a zero wrench
  Resume = 2,     ///< continue; the constraint restarts from z = 0
  SetMethod = 3,  ///< switch the constraint method
};

struct Command {
  CommandKind kind = CommandKind::None;
  Method method = Method::DFC6;  ///< for SetMethod
};

/// The input of one tick. `pose` is the tool pose (InputKind::ToolPose) or the hand target
/// (InputKind::HandTarget); its quaternion is normalised on the way in.
struct TickInput {
  Pose pose;
  std::uint32_t buttons = 0;
  Command command;
};

enum class Phase : std::uint8_t {
  Waiting = 0,    ///< before the ring is threaded at the start end
  Running = 1,    ///< the traversal: metrics accumulate
  Completed = 2,  ///< reached the far end
  TimedOut = 3,   ///< did not complete within RulesSettings::timeout_s
};

/// "waiting", "running", "completed" or "timed-out".
const char* phase_name(Phase p) noexcept;

/// What one tick produced: the wrench to render and what the game shows.
struct TickOutput {
  std::uint64_t tick = 0;  ///< index of the tick just stepped (0-based)
  Wrench wrench;           ///< to render on the tool (world frame), zero on a fault
  Pose target;             ///< the constraint's target pose
  /// Closest centreline point to the tool. Its tangent is the pathway's in the spec's tangent
  /// mode (Pathway::tangent_at): the segment's direction (Segment) or the spline's own unit
  /// tangent at the point (Spline); the target orientation and the threading rule use it. Its
  /// arc_length is NaN: the tick does not sum the whole wire's length (Session::progress and
  /// Pathway::arc_length_at give it on demand).
  ClosestPoint closest;
  ContactResult contact;  ///< ring–wire closest approach
  Phase phase = Phase::Waiting;
  double power_mW = 0.0;  ///< power delivered to the tool this tick
  bool threaded = false;
  bool off_wire = false;  ///< running, with the centreline outside the ring's hole
  Pose tool;              ///< the tool (ring) pose this tick: the input, or the simulated handle
  bool fault = false;     ///< the input was outside the workspace (in_workspace): wrench zeroed, tick not counted
  bool paused = false;
  /// What the tick did, item by item: within max_tick_work of the pathway's size (tick_work.hpp).
  TickWork work;
  /// Digest of the state after this tick, at the ticks the session's hash interval names
  /// (Session::set_hash_interval; every tick by default), else 0.
  std::uint64_t state_hash = 0;
};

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
  /// InputError unless the wire is that of config (session_pathway_spec) and has not walked yet.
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
