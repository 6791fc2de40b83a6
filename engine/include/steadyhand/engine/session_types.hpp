#pragma once
/// The session's plain types, apart from the class that steps them (MuJoCo's mjdata.h): its
/// configuration, one tick's input and output, the phase of a run. Units: mm, N, N·mm, rad, s.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/collision.hpp"
#include "steadyhand/engine/collision_settings.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/sim_handle.hpp"
#include "steadyhand/engine/tick_work.hpp"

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

}  // namespace sh
