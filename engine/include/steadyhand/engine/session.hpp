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

#include <cstdint>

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

/// Everything that defines a session apart from its inputs. Constant while it runs.
struct SessionConfig {
  PathwaySpec pathway;
  /// The session seed: the walk of the pathway uses Rng::derive(seed, pathway.walk.seed).
  std::uint64_t seed = 1;
  Method method = Method::DFC6;
  DfcParams params;
  CollisionSettings collision;
  RulesSettings rules;
};

/// The input of one tick: the tool pose the device reports (unit quaternion, normalised on the
/// way in) and its buttons.
struct TickInput {
  Pose tool;
  std::uint32_t buttons = 0;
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
  std::uint64_t tick = 0;      ///< index of the tick just stepped (0-based)
  Wrench wrench;               ///< to render on the tool (world frame), zero on a fault
  Pose target;                 ///< the constraint's target pose
  ClosestPoint closest;        ///< closest centreline point to the tool
  ContactResult contact;       ///< ring–wire closest approach
  Phase phase = Phase::Waiting;
  double progress = 0.0;       ///< arc length of the closest point / pathway length, [0, 1]
  double power_mW = 0.0;       ///< power delivered to the tool this tick
  bool threaded = false;
  bool fault = false;          ///< the input was not finite: wrench zeroed, tick not counted
  std::uint64_t state_hash = 0;
};

class Session {
 public:
  /// Validates the configuration (std::invalid_argument / InputError naming the problem) and
  /// builds the pathway, the constraint and the Bullet world.
  explicit Session(SessionConfig config);

  /// Advances exactly one 1 ms tick: wire walk → target pose → constraint wrench → collision →
  /// rules → metrics. noexcept, allocation-free.
  const TickOutput& step(const TickInput& in) noexcept;

  const SessionConfig& config() const noexcept { return config_; }
  const DfcModel& model() const noexcept { return model_; }
  const Pathway& pathway() const noexcept { return pathway_; }
  const DfcState& constraint_state() const noexcept { return dfc_; }
  const Metrics& metrics() const noexcept { return metrics_; }
  Phase phase() const noexcept { return out_.phase; }
  bool finished() const noexcept { return out_.phase == Phase::Completed || out_.phase == Phase::TimedOut; }
  /// Ticks stepped so far.
  std::uint64_t ticks() const noexcept { return ticks_; }
  /// The output of the last tick (all zero before the first).
  const TickOutput& last() const noexcept { return out_; }
  /// Digest of the full simulation state after the last tick.
  std::uint64_t state_hash() const noexcept { return out_.state_hash; }

 private:
  std::uint64_t compute_hash() const noexcept;

  SessionConfig config_;
  DfcModel model_;
  Pathway pathway_;
  RingWireCollider collider_;
  DfcState dfc_;
  Metrics metrics_;
  TickOutput out_;
  std::uint64_t ticks_ = 0;
  std::uint64_t run_start_tick_ = 0;
  Vec3 last_tool_ = Vec3::Zero();
};

}  // namespace sh
