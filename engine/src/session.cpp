#include "steadyhand/engine/session.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/state_hash.hpp"
#include "steadyhand/engine/target_pose.hpp"
#include "steadyhand/engine/tick_record.hpp"
#include "steadyhand/engine/workspace.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace sh {

const char* phase_name(Phase p) noexcept {
  switch (p) {
    case Phase::Waiting:
      return "waiting";
    case Phase::Running:
      return "running";
    case Phase::Completed:
      return "completed";
    case Phase::TimedOut:
      return "timed-out";
  }
  return "?";
}

const char* input_kind_name(InputKind k) noexcept { return k == InputKind::HandTarget ? "hand-target" : "tool-pose"; }

PathwaySpec session_pathway_spec(const SessionConfig& config) {
  PathwaySpec spec = config.pathway;
  spec.walk.seed = Rng::derive(config.seed, spec.walk.seed);
  return spec;
}

namespace {
// The shared wire, checked against the session's configuration before anything is built on it.
const SharedWire* checked_wire(const SessionConfig& config, const SharedWire* wire) {
  if (wire == nullptr) return nullptr;
  SH_DEMAND(wire->pathway().spec() == session_pathway_spec(config),
            "the session's pathway '" + config.pathway.name + "' or seed " + std::to_string(config.seed) +
                " is not the shared wire's ('" + wire->pathway().spec().name + "')");
  SH_DEMAND(wire->ticks() == 0, "a session joins the shared wire before its first tick (it has walked " +
                                    std::to_string(wire->ticks()) + ")");
  return wire;
}
}  // namespace

Session::Session(SessionConfig config) : Session(std::move(config), nullptr) {}

Session::Session(SessionConfig config, const SharedWire& wire) : Session(std::move(config), &wire) {}

Session::Session(SessionConfig config, const SharedWire* wire)
    : config_(std::move(config)),
      model_(DfcModel::make(config_.method, config_.params)),
      shared_(checked_wire(config_, wire)),
      own_pathway_(shared_ != nullptr ? nullptr : std::make_unique<Pathway>(session_pathway_spec(config_))),
      pathway_(shared_ != nullptr ? &shared_->pathway() : own_pathway_.get()),
      collider_(config_.collision, pathway_->centreline_points()),
      runs_(static_cast<std::size_t>(pathway_->centreline().run_capacity())) {
  const RulesSettings& r = config_.rules;
  if (!(r.start_zone_mm > 0) || !(r.finish_zone_mm > 0) || !(r.timeout_s > 0) ||
      !(r.thread_max_tilt_rad > 0 && r.thread_max_tilt_rad <= 1.5707963267948966))
    throw InputError("invalid rules: zones and time-out must be > 0, the tilt in (0, pi/2]");
  if (config_.input == InputKind::HandTarget) validate(config_.handle, model_.params.dt);
  cos_max_tilt_ = std::cos(r.thread_max_tilt_rad);
}

// The tick as a short list of named stages, in the order the paper's loop runs them.
const TickOutput& Session::step(const TickInput& in) noexcept {
  TickOutput& o = out_;
  o.tick = ticks_;
  apply_command(in.command);
  o.paused = paused_;
  o.work = TickWork{};
  // The state hash reads every control point, paused or not.
  o.work.control_points = static_cast<int>(pathway_->control_points().size());
  if (paused_) {
    render_nothing();
    return end_tick();
  }
  walk_wire();
  Pose input = in.pose;
  // A non-finite or absurd pose (far outside any device's reach, a quaternion far from unit) would
  // give absurd forces: it is a fault.
  o.fault = !in_workspace(input);
  if (o.fault) {
    // A faulted input renders nothing and leaves the constraint and the metrics as they were.
    render_nothing();
    ++metrics_.fault_ticks;
  } else {
    input.q.normalize();
    const Pose tool = move_tool(input);
    find_target(tool);
    render_constraint(tool);
    collide(tool);
    apply_rules(tool);
  }
  o.work.samples = pathway_->centreline().samples_computed();
  return end_tick();
}

// Commands apply at the start of the tick that carries them.
void Session::apply_command(const Command& c) noexcept {
  switch (c.kind) {
    case CommandKind::Pause:
      paused_ = true;
      break;
    case CommandKind::Resume:
      if (paused_) dfc_.ticks = 0;  // first-tick semantics: no jump from the pose before the pause
      paused_ = false;
      break;
    case CommandKind::SetMethod:
      // The parameters were validated at construction, so this cannot throw.
      model_ = DfcModel::make(c.method, config_.params);
      break;
    case CommandKind::None:
      break;
  }
}

void Session::render_nothing() noexcept {
  out_.wrench = Wrench{};
  last_wrench_ = Wrench{};
  out_.power_mW = 0.0;
}

const TickOutput& Session::end_tick() noexcept {
  ++ticks_;
  out_.state_hash = hash_if_due();
  return out_;
}

// 1. The wire walks (its samples are computed later, only where the ring is). A shared wire has
//    walked already: its owner steps it once a tick, before the sessions on it.
void Session::walk_wire() noexcept {
  if (own_pathway_) own_pathway_->step(model_.params.dt);
  assert(shared_ == nullptr || shared_->ticks() == ticks_ + 1);
}

// The tool: the input pose, or the simulated handle moved under the hand coupling and last tick's
// constraint wrench.
Pose Session::move_tool(const Pose& input) noexcept {
  out_.tool = config_.input == InputKind::HandTarget
                  ? handle_step(config_.handle, handle_, input, last_wrench_, model_.params.dt)
                  : input;
  return out_.tool;
}

// 2. Target pose: closest centreline point, ring axis along the nearer tangent (the pathway's
//    tangent mode: the segment's direction, or the spline's own tangent there).
void Session::find_target(const Pose& tool) noexcept {
  TickOutput& o = out_;
  o.closest = pathway_->nearest(tool.p, &o.work.query);
  o.closest.tangent = pathway_->tangent_at(o.closest);
  o.target = target_pose(o.closest, tool.q);
}

// 3. The constraint.
void Session::render_constraint(const Pose& tool) noexcept {
  const DfcOutput c = dfc_step(model_, dfc_, tool, out_.target);
  out_.wrench = c.wrench;
  last_wrench_ = c.wrench;
  out_.power_mW = dfc_.energy.power_mW;
}

// 4. Collision against the moved wire, near the ring.
void Session::collide(const Pose& tool) noexcept {
  TickOutput& o = out_;
  const Centreline& line = pathway_->centreline();
  const int runs = line.runs_near(tool.p, collider_.reach(), runs_, &o.work.query);
  o.contact =
      collider_.query(std::span<const WireRun>(runs_.data(), static_cast<std::size_t>(runs)), tool, o.closest.segment);
  const CollisionQueryStats cs = collider_.last_query_stats();
  o.work.broadphase_points = cs.broadphase_points;
  o.work.tested_segments = cs.tested_segments;
  o.work.narrowphase_pairs = cs.narrowphase_pairs;
}

// 5. Rules: threading, the start, the traversal's metrics, completion and the time-out. The
//    arc-length tests sum the wire only near its ends (Centreline).
void Session::apply_rules(const Pose& tool) noexcept {
  TickOutput& o = out_;
  const Centreline& line = pathway_->centreline();
  const double dt = model_.params.dt;
  const Vec3 axis = tool.q * Vec3::UnitZ();
  const double cos_tilt = std::fabs(axis.dot(o.closest.tangent));
  o.threaded = o.closest.distance < config_.collision.ring_inner_radius && cos_tilt >= cos_max_tilt_;
  const double t_now = static_cast<double>(ticks_ + 1) * dt;
  if (o.phase == Phase::Waiting && o.threaded && line.arc_length_at_most(o.closest, config_.rules.start_zone_mm)) {
    o.phase = Phase::Running;
    run_start_tick_ = ticks_;
    last_tool_ = tool.p;
  }
  if (o.phase == Phase::Running) {
    accumulate_metrics(tool);
    if (o.threaded && line.within_of_end(o.closest, config_.rules.finish_zone_mm)) {
      o.phase = Phase::Completed;
      metrics_.completion_s = static_cast<double>(ticks_ + 1 - run_start_tick_) * dt;
    }
  }
  if ((o.phase == Phase::Waiting || o.phase == Phase::Running) && t_now >= config_.rules.timeout_s)
    o.phase = Phase::TimedOut;
}

// 6. Metrics over the traversal.
void Session::accumulate_metrics(const Pose& tool) noexcept {
  TickOutput& o = out_;
  Metrics& m = metrics_;
  ++m.traversal_ticks;
  // A ring off the wire (the centreline outside its hole) has had the wire pass through its
  // body: a real ring cannot get there without touching. It counts as contact, separation 0.
  o.off_wire = o.closest.distance >= config_.collision.ring_inner_radius;
  if (o.contact.contact || o.off_wire) ++m.contact_ticks;
  m.separation_sum_mm += o.off_wire ? 0.0 : o.contact.separation;
  m.power_sum_mW += o.power_mW;
  m.energy_absorbed_mJ -= o.power_mW * model_.params.dt;
  m.path_length_mm += (tool.p - last_tool_).norm();
  m.peak_force_N = std::max(m.peak_force_N, o.wrench.force.norm());
  m.peak_torque_Nmm = std::max(m.peak_torque_Nmm, o.wrench.torque.norm());
  last_tool_ = tool.p;
}

std::uint64_t Session::hash_if_due() noexcept {
  // ticks_ is already the next tick's index: the tick just stepped is ticks_ - 1.
  last_hashed_ = hash_interval_ > 0 && is_keyframe_tick(ticks_ - 1, hash_interval_);
  return last_hashed_ ? compute_hash() : 0;
}

double Session::progress() const noexcept { return pathway_->centreline().progress_at(out_.closest); }

std::uint64_t Session::compute_hash() const noexcept {
  StateHasher h;
  h.add(ticks_).add(run_start_tick_).add(static_cast<std::uint64_t>(out_.phase));
  h.add(pathway_->state_hash());
  h.add(dfc_.x_prev).add(dfc_.q_prev).add(dfc_.z_t).add(dfc_.z_r).add(dfc_.ticks);
  h.add(dfc_.energy.work_mJ).add(dfc_.energy.stored_mJ);
  h.add(out_.wrench.force).add(out_.wrench.torque).add(out_.target.p).add(out_.target.q);
  h.add(out_.closest.segment).add(out_.closest.t);
  h.add(out_.contact.contact).add(out_.contact.separation).add(out_.contact.penetration).add(out_.contact.segment);
  const Metrics& m = metrics_;
  h.add(m.traversal_ticks).add(m.contact_ticks).add(m.fault_ticks).add(m.separation_sum_mm).add(m.power_sum_mW);
  h.add(m.energy_absorbed_mJ).add(m.path_length_mm).add(m.peak_force_N).add(m.peak_torque_Nmm).add(m.completion_s);
  h.add(last_tool_).add(paused_).add(static_cast<std::uint64_t>(model_.method));
  if (config_.input == InputKind::HandTarget) h.add(handle_.tool.p).add(handle_.tool.q).add(handle_.v).add(handle_.w);
  return h.value();
}

}  // namespace sh
