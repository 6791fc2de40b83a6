#include "steadyhand/devices/participant.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/base/number_format.hpp"
#include "steadyhand/constraints/so3.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/target_pose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace sh {

namespace {

struct Check {
  const char* key;
  double v;
  double lo;
  bool lo_open;
  double hi;
};

// The documented ranges of ParticipantParams, in declaration order.
void checks_of(const ParticipantParams& p, Check (&c)[18]) {
  const Check all[18] = {
      {"reaction_delay_s", p.reaction_delay_s, 0.0, false, 0.5},
      {"bandwidth_hz", p.bandwidth_hz, 0.2, false, 20.0},
      {"position_gain_per_s", p.position_gain_per_s, 0.0, false, 20.0},
      {"orientation_gain_per_s", p.orientation_gain_per_s, 0.0, false, 20.0},
      {"prediction_s", p.prediction_s, 0.0, false, 0.5},
      {"progress_speed_mm_s", p.progress_speed_mm_s, 0.0, true, 50.0},
      {"lead_mm", p.lead_mm, 0.0, true, 50.0},
      {"start_arc_mm", p.start_arc_mm, 0.0, false, 15.0},
      {"tremor_mm", p.tremor_mm, 0.0, false, 2.0},
      {"tremor_rad", p.tremor_rad, 0.0, false, 0.1},
      {"tremor_hz", p.tremor_hz, 8.0, false, 12.0},
      {"depth_gain", p.depth_gain, 0.1, false, 1.5},
      {"depth_bias_mm", p.depth_bias_mm, -5.0, false, 5.0},
      {"depth_noise_mm", p.depth_noise_mm, 0.0, false, 5.0},
      {"depth_noise_tau_s", p.depth_noise_tau_s, 0.01, false, 5.0},
      {"position_dwell_s", p.position_dwell_s, 0.1, false, 20.0},
      {"orientation_dwell_s", p.orientation_dwell_s, 0.1, false, 20.0},
      {"attention_suppression", p.attention_suppression, 0.0, false, 1.0},
  };
  std::copy(std::begin(all), std::end(all), std::begin(c));
}

bool in_range(const Check& c, double v) { return std::isfinite(v) && (c.lo_open ? v > c.lo : v >= c.lo) && v <= c.hi; }

std::string range_text(const Check& c) {
  return std::string(c.lo_open ? "(" : "[") + format_double(c.lo) + ", " + format_double(c.hi) + "]";
}

void check_view_axis(const Vec3& v, const char* what) {
  if (!v.allFinite() || v.norm() < 1e-9)
    throw InputError(std::string("invalid ") + what + " view_axis: must be a finite non-zero vector");
}

}  // namespace

void validate(const ParticipantParams& p) {
  Check c[18];
  checks_of(p, c);
  for (const Check& x : c)
    if (!in_range(x, x.v))
      throw InputError(std::string("invalid participant parameter ") + x.key + " = " + format_double(x.v) +
                       ": must be in " + range_text(x));
  check_view_axis(p.view_axis, "participant");
}

namespace {
// The population's ranges in the same order as checks_of().
const ParamRange* ranges_of(const ParticipantPopulation& pop, const ParamRange* (&r)[18]) {
  const ParamRange* all[18] = {&pop.reaction_delay_s,
                               &pop.bandwidth_hz,
                               &pop.position_gain_per_s,
                               &pop.orientation_gain_per_s,
                               &pop.prediction_s,
                               &pop.progress_speed_mm_s,
                               &pop.lead_mm,
                               &pop.start_arc_mm,
                               &pop.tremor_mm,
                               &pop.tremor_rad,
                               &pop.tremor_hz,
                               &pop.depth_gain,
                               &pop.depth_bias_mm,
                               &pop.depth_noise_mm,
                               &pop.depth_noise_tau_s,
                               &pop.position_dwell_s,
                               &pop.orientation_dwell_s,
                               &pop.attention_suppression};
  std::copy(std::begin(all), std::end(all), std::begin(r));
  return r[0];
}
double* fields_of(ParticipantParams& p, double* (&f)[18]) {
  double* all[18] = {&p.reaction_delay_s,
                     &p.bandwidth_hz,
                     &p.position_gain_per_s,
                     &p.orientation_gain_per_s,
                     &p.prediction_s,
                     &p.progress_speed_mm_s,
                     &p.lead_mm,
                     &p.start_arc_mm,
                     &p.tremor_mm,
                     &p.tremor_rad,
                     &p.tremor_hz,
                     &p.depth_gain,
                     &p.depth_bias_mm,
                     &p.depth_noise_mm,
                     &p.depth_noise_tau_s,
                     &p.position_dwell_s,
                     &p.orientation_dwell_s,
                     &p.attention_suppression};
  std::copy(std::begin(all), std::end(all), std::begin(f));
  return f[0];
}
}  // namespace

void ParticipantPopulation::validate() const {
  const ParamRange* r[18];
  ranges_of(*this, r);
  Check c[18];
  checks_of(ParticipantParams{}, c);
  for (int i = 0; i < 18; ++i) {
    if (!(r[i]->lo <= r[i]->hi) || !in_range(c[i], r[i]->lo) || !in_range(c[i], r[i]->hi))
      throw InputError(std::string("invalid population range ") + c[i].key + " = [" + format_double(r[i]->lo) + ", " +
                       format_double(r[i]->hi) + "]: must be ordered and inside " + range_text(c[i]));
  }
  check_view_axis(view_axis, "population");
}

ParticipantParams ParticipantPopulation::sample(std::uint64_t seed, std::uint64_t index) const noexcept {
  ParticipantParams p;
  const ParamRange* r[18];
  ranges_of(*this, r);
  double* f[18];
  fields_of(p, f);
  // One generator per participant, one draw per parameter in a fixed order.
  Rng rng(Rng::derive(seed, index));
  for (int i = 0; i < 18; ++i) {
    const double u = rng.uniform();
    *f[i] = r[i]->lo == r[i]->hi ? r[i]->lo : std::min(r[i]->hi, r[i]->lo + (r[i]->hi - r[i]->lo) * u);
  }
  p.view_axis = view_axis;
  return p;
}

ScriptedParticipant::ScriptedParticipant(const ParticipantParams& params, std::uint64_t seed, double dt)
    : p_(params), dt_(dt), delay_ticks_(0), rng_(seed) {
  validate(p_);
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("participant: dt must be > 0");
  delay_ticks_ = static_cast<int>(std::llround(p_.reaction_delay_s / dt));
  delay_line_.resize(static_cast<std::size_t>(delay_ticks_) + 1);
  view_ = p_.view_axis.normalized();
  // Backward-Euler first-order low-pass: y += a (u − y), a = ω dt / (1 + ω dt).
  const double w = 2.0 * std::numbers::pi * p_.bandwidth_hz * dt;
  alpha_ = w / (1.0 + w);
  // Tremor phasors: random phases, frequencies detuned by up to ±3 % per axis so the axes beat.
  for (int i = 0; i < 6; ++i) {
    const double phase = 2.0 * std::numbers::pi * rng_.uniform();
    const double f = p_.tremor_hz * (1.0 + 0.06 * (rng_.uniform() - 0.5));
    tc_[i] = std::cos(phase);
    ts_[i] = std::sin(phase);
    rc_[i] = std::cos(2.0 * std::numbers::pi * f * dt);
    rs_[i] = std::sin(2.0 * std::numbers::pi * f * dt);
  }
  focus_ = rng_.uniform() < 0.5 ? Attention::Position : Attention::Orientation;
  focus_left_s_ =
      (focus_ == Attention::Position ? p_.position_dwell_s : p_.orientation_dwell_s) * (0.5 + rng_.uniform());
  depth_noise_ = p_.depth_noise_mm * rng_.normal();
}

void ScriptedParticipant::start(std::span<const Vec3> centreline, std::span<const double> arc) noexcept {
  Vec3 point, tangent;
  const double start = std::min(p_.start_arc_mm, arc.back());
  aim_u_ = arc.back() > 0 ? start / arc.back() : 0.0;
  point_at_arc(centreline, arc, start, &point, &tangent);
  hand_.p = point;
  hand_.q = shortest_arc(Vec3::UnitZ(), tangent);
  // Until the delay has passed it sees the scene as it was at the start: threaded, at rest.
  Percept first;
  first.tool = hand_;
  first.closest = point;
  first.tangent = tangent;
  first.tool_arc_mm = start;
  first.length_mm = arc.back();
  first.aim_u = aim_u_;
  std::fill(delay_line_.begin(), delay_line_.end(), first);
  e_prev_ = Vec3::Zero();
  de_f_ = Vec3::Zero();
  started_ = true;
}

Pose ScriptedParticipant::next(std::span<const Vec3> centreline, std::span<const double> arc, const Pose& tool,
                               double dt) noexcept {
  const bool first = !started_;
  if (first) start(centreline, arc);
  const Pose& t = first ? hand_ : tool;
  return step(centreline, arc, t, closest_point_exhaustive(centreline, t.p), dt);
}

Pose ScriptedParticipant::next(const Session& s, double dt) noexcept {
  const Pathway& pw = s.pathway();
  if (!started_ || s.ticks() == 0) {
    if (!started_) start(pw.centreline_points(), pw.arc_lengths());
    return step(pw.centreline_points(), pw.arc_lengths(), hand_, pw.closest_point(hand_.p), dt);
  }
  // The session's last tick already found the closest point to its tool on this very centreline
  // (the wire walks at the start of a tick, so it has not moved since).
  return step(pw.centreline_points(), pw.arc_lengths(), s.last().tool, s.last().closest, dt);
}

Pose ScriptedParticipant::step(std::span<const Vec3> centreline, std::span<const double> arc, const Pose& tool,
                               const ClosestPoint& cp, double dt) noexcept {
  (void)centreline;
  const double length = arc.back();

  // 1. Perception through the delay line: write now, read what was written delay_ticks_ ago.
  const int n = static_cast<int>(delay_line_.size());
  Percept& now = delay_line_[static_cast<std::size_t>(head_)];
  now.tool = tool;
  now.closest = cp.point;
  now.tangent = cp.tangent;
  now.tool_arc_mm = cp.arc_length;
  now.length_mm = length;
  now.aim_u = aim_u_;
  head_ = (head_ + 1) % n;
  const Percept& o = delay_line_[static_cast<std::size_t>(head_ % n)];

  // 2. The aim advances along the wire, but waits for a tool that falls behind.
  if (length > 0 && o.length_mm > 0)
    aim_u_ = std::min({aim_u_ + p_.progress_speed_mm_s * dt / length, (o.tool_arc_mm + p_.lead_mm) / o.length_mm, 1.0});

  const double a_pos = focus_ == Attention::Position ? 1.0 : 1.0 - p_.attention_suppression;
  const double a_ori = focus_ == Attention::Orientation ? 1.0 : 1.0 - p_.attention_suppression;

  // Lateral error of the tool, distorted along the view axis (depth is hard to judge on a screen).
  Vec3 e = o.closest - o.tool.p;
  const double ef = e.dot(view_);
  e += (p_.depth_gain * ef + p_.depth_bias_mm + depth_noise_ - ef) * view_;
  // Partial delay compensation: extrapolate along the error's filtered rate.
  de_f_ += alpha_ * ((e - e_prev_) / dt - de_f_);
  e_prev_ = e;
  e += p_.prediction_s * de_f_;
  const double along = std::clamp(o.aim_u * o.length_mm - o.tool_arc_mm, -p_.lead_mm, p_.lead_mm);
  const Vec3 v_cmd = p_.position_gain_per_s * (a_pos * e + along * o.tangent);

  // Tilt of the ring axis from the (nearer sign of the) tangent, as a rotation vector; tilts in
  // depth (about axes across the view) are seen scaled by depth_gain.
  const Vec3 axis = o.tool.q * Vec3::UnitZ();
  const Vec3 tan = axis.dot(o.tangent) < 0 ? Vec3(-o.tangent) : o.tangent;
  const Vec3 c = axis.cross(tan);
  const double sn = c.norm();
  Vec3 r = sn > 1e-12 ? Vec3(c * (std::atan2(sn, axis.dot(tan)) / sn)) : Vec3::Zero();
  const double rf = r.dot(view_);
  r = rf * view_ + p_.depth_gain * (r - rf * view_);
  const Vec3 w_cmd = (p_.orientation_gain_per_s * a_ori) * r;

  // 3. Limited bandwidth, then the hand integrates the filtered velocity.
  v_f_ += alpha_ * (v_cmd - v_f_);
  w_f_ += alpha_ * (w_cmd - w_f_);
  hand_.p += dt * v_f_;
  hand_.q = (exp_map(dt * w_f_) * hand_.q).normalized();

  // 4. Tremor on top: rotate each phasor by its per-tick angle, renormalise to first order.
  for (int i = 0; i < 6; ++i) {
    const double c0 = tc_[i] * rc_[i] - ts_[i] * rs_[i];
    const double s0 = ts_[i] * rc_[i] + tc_[i] * rs_[i];
    const double k = 1.5 - 0.5 * (c0 * c0 + s0 * s0);
    tc_[i] = k * c0;
    ts_[i] = k * s0;
  }
  Pose out;
  out.p = hand_.p + p_.tremor_mm * Vec3(ts_[0], ts_[1], ts_[2]);
  out.q = (exp_map(p_.tremor_rad * Vec3(ts_[3], ts_[4], ts_[5])) * hand_.q).normalized();

  // Attention switches after a random dwell; the depth noise is an Ornstein–Uhlenbeck process.
  focus_left_s_ -= dt;
  if (focus_left_s_ <= 0.0) {
    focus_ = focus_ == Attention::Position ? Attention::Orientation : Attention::Position;
    focus_left_s_ +=
        (focus_ == Attention::Position ? p_.position_dwell_s : p_.orientation_dwell_s) * (0.5 + rng_.uniform());
  }
  const double k = dt / p_.depth_noise_tau_s;
  depth_noise_ += -k * depth_noise_ + p_.depth_noise_mm * std::sqrt(2.0 * k) * rng_.normal();
  return out;
}

}  // namespace sh
