#pragma once
/// A scripted participant: a seeded simulated user who steers the ring along the moving wire
/// through the simulated handle (InputKind::HandTarget), as the study runs it.
///
/// The model, per 1 ms tick:
///  1. Perception. It sees the scene `reaction_delay_s` late (a preallocated ring buffer of past
///     percepts): the TOOL pose (what the ring actually did under the constraint, not its own hand
///     command), the closest centreline point and tangent to the tool, and its aim point along the
///     wire. Along the virtual camera's view axis the perceived lateral error is scaled by
///     `depth_gain`, offset by `depth_bias_mm` and blurred by an Ornstein–Uhlenbeck noise of std
///     `depth_noise_mm`; orientation errors that tilt the ring axis in depth are scaled by the same
///     gain.
///  2. Decision. The aim is a point ahead along the wire that advances at `progress_speed_mm_s`,
///     never more than `lead_mm` ahead of the (perceived) tool, with the ring axis along the
///     tangent. The perceived lateral error is extrapolated by `prediction_s` along its (filtered)
///     rate, a partial compensation of the delay. The hand velocity command is proportional to the perceived errors of
///     the tool: lateral (tool → closest centreline point) and along-track (towards the aim) with
///     `position_gain_per_s`, the ring-axis tilt with `orientation_gain_per_s`.
///  3. Attention alternates between position and orientation (the paper's section VI: a user
///     often does not notice an error in one while focused on the other). Each focus lasts a
///     random dwell (uniform in [0.5, 1.5] × its mean); the unattended channel's correction is
///     multiplied by (1 − attention_suppression). Progress along the wire is not suppressed.
///  4. Action. The command passes a first-order low-pass of cutoff `bandwidth_hz` (the control
///     bandwidth) and is integrated into the hand target; physiological tremor (a sinusoid per
///     axis near `tremor_hz` with seeded phases and slight detuning) is added on top.
/// Because the correction acts on the perceived TOOL error, a constraint that resists or redirects
/// the tool changes what the participant does next.
///
/// Units: mm, rad, s, Hz. All per-tick members are noexcept and allocation-free; a seed gives
/// bit-identical hand targets.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace sh {

/// One participant. Each field's documented range is what validate() accepts.
struct ParticipantParams {
  double reaction_delay_s = 0.2;        ///< visual reaction delay, s, [0, 0.5]
  double bandwidth_hz = 3.0;            ///< cutoff of the low-pass on the hand command, Hz, [0.2, 20]
  double position_gain_per_s = 5.0;     ///< hand speed per mm of perceived position error, 1/s, [0, 20]
  double orientation_gain_per_s = 2.5;  ///< hand angular speed per rad of perceived tilt, 1/s, [0, 20]
  double prediction_s = 0.2;            ///< look-ahead on the perceived error's rate (delay compensation), s, [0, 0.5]
  double progress_speed_mm_s = 10.0;    ///< speed of the aim along the wire, mm/s, (0, 50]
  double lead_mm = 8.0;                 ///< the aim stays at most this far ahead of the tool, mm, (0, 50]
  double start_arc_mm = 4.0;            ///< where along the wire it starts (threaded), mm, [0, 15]
  double tremor_mm = 0.1;               ///< tremor amplitude per axis in position, mm, [0, 2]
  double tremor_rad = 0.005;            ///< tremor amplitude per axis in orientation, rad, [0, 0.1]
  double tremor_hz = 10.0;              ///< tremor frequency, Hz, [8, 12]
  double depth_gain = 0.7;              ///< scale of the perceived error along the view axis, [0.1, 1.5]
  double depth_bias_mm = 0.5;           ///< bias of the perceived error along the view axis, mm, [−5, 5]
  double depth_noise_mm = 1.0;          ///< std of the perceived depth-error noise, mm, [0, 5]
  double depth_noise_tau_s = 0.3;       ///< correlation time of that noise, s, [0.01, 5]
  double position_dwell_s = 2.0;        ///< mean time focused on position, s, [0.1, 20]
  double orientation_dwell_s = 1.0;     ///< mean time focused on orientation, s, [0.1, 20]
  double attention_suppression = 0.7;   ///< fraction of the unattended channel's correction lost, [0, 1]
  Vec3 view_axis = Vec3::UnitY();       ///< the virtual camera's viewing direction (world), normalised on use
};

/// Throws InputError naming the first parameter outside its documented range.
void validate(const ParticipantParams& p);

/// A uniform interval [lo, hi] of one parameter (lo == hi: a fixed value).
struct ParamRange {
  double lo = 0.0;
  double hi = 0.0;
};

/// A population: each parameter of participant i is drawn uniformly from its range by a
/// generator seeded from (seed, i), so participant i is the same whatever else is sampled.
/// The default ranges are the calibrated default population (calibrated against the paper's
/// UC row only; see the report of `steadyhand participant`).
struct ParticipantPopulation {
  ParamRange reaction_delay_s{0.15, 0.25};
  ParamRange bandwidth_hz{2.5, 3.5};
  ParamRange position_gain_per_s{4.0, 5.5};
  ParamRange orientation_gain_per_s{1.5, 3.5};
  ParamRange prediction_s{0.15, 0.22};
  ParamRange progress_speed_mm_s{8.0, 12.0};
  ParamRange lead_mm{6.0, 10.0};
  ParamRange start_arc_mm{4.0, 4.0};
  ParamRange tremor_mm{0.05, 0.2};
  ParamRange tremor_rad{0.002, 0.01};
  ParamRange tremor_hz{8.0, 12.0};
  ParamRange depth_gain{0.5, 0.9};
  ParamRange depth_bias_mm{-1.0, 1.0};
  ParamRange depth_noise_mm{0.5, 1.5};
  ParamRange depth_noise_tau_s{0.2, 0.5};
  ParamRange position_dwell_s{1.0, 3.0};
  ParamRange orientation_dwell_s{0.5, 1.5};
  ParamRange attention_suppression{0.5, 0.9};
  Vec3 view_axis = Vec3::UnitY();

  /// Participant `index` of this population for `seed`: deterministic, within every range.
  ParticipantParams sample(std::uint64_t seed, std::uint64_t index) const noexcept;

  /// Throws InputError when a range is reversed or leaves the documented range.
  void validate() const;
};

/// Which channel the participant attends to.
enum class Attention : std::uint8_t { Position = 0, Orientation = 1 };

/// What the participant saw at one tick (stored in the delay line).
struct Percept {
  Pose tool;                     ///< the tool (ring) pose
  Vec3 closest = Vec3::Zero();   ///< closest centreline point to the tool, mm
  Vec3 tangent = Vec3::UnitZ();  ///< unit tangent there
  double tool_arc_mm = 0.0;      ///< arc length of that point, mm
  double length_mm = 0.0;        ///< length of the wire then, mm
  double aim_u = 0.0;            ///< the aim as a fraction of the wire's length, [0, 1]
};

class ScriptedParticipant {
 public:
  /// Validates `params` (InputError) and preallocates the delay line for a tick of
  /// `dt` seconds. `seed` drives tremor phases, depth noise and attention switches.
  ScriptedParticipant(const ParticipantParams& params, std::uint64_t seed, double dt = 0.001);

  /// The hand target for the session's next tick (of dt seconds), from the session as it is now:
  /// its pathway centreline and the tool of its last tick. Before the first tick the hand is
  /// placed at start_arc_mm on the centreline, axis along the tangent (threaded). The delay line
  /// counts ticks, sized with the constructor's dt. noexcept, no allocation.
  Pose next(const Session& s, double dt) noexcept;

  /// The same for an explicit centreline (≥ 2 points, with its cumulative arc lengths) and the
  /// tool pose the last tick produced (ignored on the first call: the tool is then the hand).
  Pose next(std::span<const Vec3> centreline, std::span<const double> arc, const Pose& tool, double dt) noexcept;

  const ParticipantParams& params() const noexcept { return p_; }
  /// The delay in ticks: round(reaction_delay_s / dt).
  int delay_ticks() const noexcept { return delay_ticks_; }
  Attention attention() const noexcept { return focus_; }
  /// The hand target without tremor, mm / rad.
  const Pose& hand() const noexcept { return hand_; }
  /// The current aim as a fraction of the wire's length (the wire stretches as it walks, so the
  /// aim is kept as a fraction rather than an arc length), [0, 1].
  double aim_fraction() const noexcept { return aim_u_; }

 private:
  void start(std::span<const Vec3> centreline, std::span<const double> arc) noexcept;
  Pose step(std::span<const Vec3> centreline, std::span<const double> arc, const Pose& tool, const ClosestPoint& cp,
            double dt) noexcept;

  ParticipantParams p_;
  double dt_;
  int delay_ticks_;
  Rng rng_;
  Vec3 view_;
  std::vector<Percept> delay_line_;  // size delay_ticks_ + 1, written once per tick
  int head_ = 0;
  bool started_ = false;
  Pose hand_;
  Vec3 v_f_ = Vec3::Zero();  // filtered hand velocity, mm/s
  Vec3 w_f_ = Vec3::Zero();  // filtered hand angular velocity, rad/s
  double aim_u_ = 0.0;
  Vec3 e_prev_ = Vec3::Zero();  // last perceived lateral error, mm
  Vec3 de_f_ = Vec3::Zero();    // its filtered rate, mm/s
  double depth_noise_ = 0.0;
  Attention focus_ = Attention::Position;
  double focus_left_s_ = 0.0;
  // Tremor: one unit phasor (cos, sin) per axis, 3 translational + 3 rotational, rotated each tick.
  double tc_[6] = {}, ts_[6] = {}, rc_[6] = {}, rs_[6] = {};
  double alpha_ = 0.0;  // low-pass coefficient per tick
};

}  // namespace sh
