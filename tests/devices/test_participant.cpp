// Scripted participants: determinism, population sampling, completion, the reaction delay, the
// attention suppression, and the behavioural direction of DFC6 against UC.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/participant.hpp"
#include "steadyhand/devices/participant_run.hpp"
#include "steadyhand/devices/scripted_device.hpp"

#include "steadyhand/engine/pathway_spec.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace sh {
namespace {

SessionConfig config_for(int pathway, Method m, std::uint64_t seed) {
  SessionConfig c;
  c.pathway = load_pathway_spec(builtin_pathway_path(pathway, std::string(STEADYHAND_SOURCE_DIR) + "/assets"));
  c.seed = seed;
  c.method = m;
  c.input = InputKind::HandTarget;
  return c;
}

bool same_bits(const Pose& a, const Pose& b) {
  return std::memcmp(a.p.data(), b.p.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.q.coeffs().data(), b.q.coeffs().data(), 4 * sizeof(double)) == 0;
}

std::vector<Pose> hand_targets(std::uint64_t participant_rng_seed, int ticks) {
  Session s(config_for(1, Method::DFC6, 3));
  ScriptedParticipant p(ParticipantPopulation{}.sample(3, 0), participant_rng_seed);
  std::vector<Pose> out;
  TickInput in;
  for (int i = 0; i < ticks; ++i) {
    in.pose = p.next(s, 0.001);
    out.push_back(in.pose);
    s.step(in);
  }
  return out;
}

TEST(ScriptedParticipant, SameSeedGivesBitIdenticalHandTargets) {
  const auto a = hand_targets(11, 3000);
  const auto b = hand_targets(11, 3000);
  const auto c = hand_targets(12, 3000);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(same_bits(a[i], b[i])) << "tick " << i;
    differ += same_bits(a[i], c[i]) ? 0 : 1;
  }
  EXPECT_GT(differ, 2900);  // another seed: another tremor, noise and attention
}

TEST(ParticipantPopulation, SamplingIsReproducibleAndWithinTheRanges) {
  const ParticipantPopulation pop;
  pop.validate();
  for (std::uint64_t i = 0; i < 50; ++i) {
    const ParticipantParams a = pop.sample(5, i);
    const ParticipantParams b = pop.sample(5, i);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
    EXPECT_NO_THROW(validate(a));
    EXPECT_GE(a.reaction_delay_s, pop.reaction_delay_s.lo);
    EXPECT_LE(a.reaction_delay_s, pop.reaction_delay_s.hi);
    EXPECT_GE(a.tremor_hz, 8.0);
    EXPECT_LE(a.tremor_hz, 12.0);
    EXPECT_GE(a.position_gain_per_s, pop.position_gain_per_s.lo);
    EXPECT_LE(a.position_gain_per_s, pop.position_gain_per_s.hi);
    EXPECT_GE(a.attention_suppression, pop.attention_suppression.lo);
    EXPECT_LE(a.attention_suppression, pop.attention_suppression.hi);
    EXPECT_GE(a.depth_gain, pop.depth_gain.lo);
    EXPECT_LE(a.depth_gain, pop.depth_gain.hi);
  }
  EXPECT_NE(pop.sample(5, 0).reaction_delay_s, pop.sample(5, 1).reaction_delay_s);
  EXPECT_NE(pop.sample(5, 0).reaction_delay_s, pop.sample(6, 0).reaction_delay_s);
}

TEST(ParticipantPopulation, RejectsParametersOutsideTheDocumentedRanges) {
  ParticipantParams p;
  p.reaction_delay_s = 0.6;
  try {
    validate(p);
    FAIL() << "accepted a 0.6 s delay";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reaction_delay_s"), std::string::npos) << e.what();
  }
  ParticipantPopulation pop;
  pop.tremor_hz = {7.0, 9.0};
  EXPECT_THROW(pop.validate(), InputError);
}

TEST(ScriptedParticipant, CompletesPathway1UnconstrainedWithinTheTimeLimit) {
  SessionConfig c = config_for(1, Method::UC, 1);
  c.rules.timeout_s = 90.0;
  const ParticipantRunResult r = run_participant(c, ParticipantPopulation{}.sample(1, 0), participant_seed(1, 0));
  EXPECT_EQ(r.phase, Phase::Completed);
  EXPECT_GT(r.metrics.completion_s, 15.0);
  EXPECT_LT(r.metrics.completion_s, 90.0);
}

// A straight wire along +x (static), optionally shifted sideways by `dy` mm.
struct Line {
  std::vector<Vec3> pts;
  std::vector<double> arc;
  explicit Line(double dy) {
    for (int i = 0; i <= 100; ++i) pts.emplace_back(2.5 * i, dy, 0.0);
    arc.resize(pts.size());
    cumulative_arc_length(pts, arc);
  }
};

TEST(ScriptedParticipant, AStepInTheWireReachesTheHandOnlyAfterTheReactionDelay) {
  ParticipantParams prm;
  prm.reaction_delay_s = 0.18;
  ScriptedParticipant a(prm, 4), b(prm, 4);
  ASSERT_EQ(a.delay_ticks(), 180);
  const Line straight(0.0), shifted(2.0);
  const int step_tick = 500;
  Pose ta, tb;  // the tool follows the hand exactly here
  int first_difference = -1;
  for (int k = 0; k < 1200 && first_difference < 0; ++k) {
    ta = a.next(straight.pts, straight.arc, ta, 0.001);
    const Line& wire_b = k >= step_tick ? shifted : straight;
    tb = b.next(wire_b.pts, wire_b.arc, tb, 0.001);
    if (!same_bits(ta, tb)) first_difference = k;
  }
  EXPECT_EQ(first_difference, step_tick + a.delay_ticks());
  // And it then moves towards the shifted wire (+y).
  for (int k = 0; k < 300; ++k) {
    ta = a.next(straight.pts, straight.arc, ta, 0.001);
    tb = b.next(shifted.pts, shifted.arc, tb, 0.001);
  }
  EXPECT_GT(b.hand().p.y() - a.hand().p.y(), 0.5);
}

// Mean lateral hand speed toward a wire 2 mm away from a tool that does not move, split by focus.
void lateral_speed_by_focus(double suppression, double* pos_focus, double* ori_focus) {
  ParticipantParams prm;
  prm.attention_suppression = suppression;
  prm.position_dwell_s = 1.5;
  prm.orientation_dwell_s = 1.5;
  prm.tremor_mm = 0.0;
  prm.depth_noise_mm = 0.0;
  prm.depth_bias_mm = 0.0;
  prm.prediction_s = 0.0;
  ScriptedParticipant p(prm, 9);
  const Line wire(2.0);
  Pose tool;
  tool.p = Vec3(20.0, 0.0, 0.0);
  tool.q = Quat(Eigen::AngleAxisd(1.5707963267948966, Vec3::UnitY()));  // ring axis along +x
  double sum[2] = {0, 0};
  int n[2] = {0, 0};
  Attention last = p.attention();
  int since_switch = 0;
  double y_prev = 0.0;
  p.next(wire.pts, wire.arc, tool, 0.001);
  y_prev = p.hand().p.y();
  for (int k = 0; k < 20000; ++k) {
    const Attention focus = p.attention();
    p.next(wire.pts, wire.arc, tool, 0.001);
    since_switch = focus == last ? since_switch + 1 : 0;
    last = focus;
    // Skip the filter's settling and the delay after each switch.
    if (since_switch > 600) {
      sum[static_cast<int>(focus)] += (p.hand().p.y() - y_prev) / 0.001;
      ++n[static_cast<int>(focus)];
    }
    y_prev = p.hand().p.y();
  }
  ASSERT_GT(n[0], 1000);
  ASSERT_GT(n[1], 1000);
  *pos_focus = sum[0] / n[0];
  *ori_focus = sum[1] / n[1];
}

TEST(ScriptedParticipant, PositionCorrectionIsSuppressedWhileAttendingToOrientation) {
  double pos = 0, ori = 0;
  lateral_speed_by_focus(0.8, &pos, &ori);
  EXPECT_GT(pos, 5.0);  // gain 5/s × 2 mm at full attention
  EXPECT_NEAR(ori / pos, 0.2, 0.05);
  lateral_speed_by_focus(0.0, &pos, &ori);
  EXPECT_NEAR(ori / pos, 1.0, 0.05);
}

TEST(ScriptedDevice, IsAHandTargetDeviceThatFeedsTheParticipantsHand) {
  Session s(config_for(2, Method::DFC6, 2));
  const ParticipantParams prm = ParticipantPopulation{}.sample(2, 1);
  ScriptedDevice dev(s, prm, 77);
  const DeviceCapabilities caps = dev.capabilities();
  EXPECT_STREQ(caps.name, "scripted");
  EXPECT_EQ(caps.input, InputKind::HandTarget);
  EXPECT_EQ(caps.actuated_dof, 0);
  Session s2(config_for(2, Method::DFC6, 2));
  ScriptedParticipant direct(prm, 77);
  TickInput in, in2;
  for (int k = 0; k < 500; ++k) {
    const DeviceSample d = dev.exchange(s.last().wrench);
    EXPECT_EQ(d.fault, DeviceFault::None);
    in.pose = d.pose;
    in2.pose = direct.next(s2, 0.001);
    ASSERT_TRUE(same_bits(in.pose, in2.pose)) << k;
    s.step(in);
    s2.step(in2);
  }
  EXPECT_EQ(s.state_hash(), s2.state_hash());
}

// The behavioural check: the participant reacts to the constraint, so with DFC6 the same people
// on the same wires keep the ring farther from the wire and touch it less than unconstrained.
// Only the direction is asserted; it is a property of the method, not a tuned number.
TEST(ScriptedParticipant, Dfc6GivesLargerSeparationAndLessContactThanUnconstrained) {
  const ParticipantPopulation pop;
  for (int pathway : {1, 4}) {
    double sep[2] = {0, 0}, contact[2] = {0, 0};
    for (std::uint64_t i = 0; i < 3; ++i) {
      int k = 0;
      for (Method m : {Method::UC, Method::DFC6}) {
        SessionConfig c = config_for(pathway, m, 21);
        c.rules.timeout_s = 60.0;
        const ParticipantRunResult r = run_participant(c, pop.sample(21, i), participant_seed(21, i));
        sep[k] += r.metrics.mean_separation_mm() / 3.0;
        contact[k] += r.metrics.contact_percent() / 3.0;
        ++k;
      }
    }
    EXPECT_GT(sep[1], sep[0]) << "pathway " << pathway;
    EXPECT_LT(contact[1], contact[0]) << "pathway " << pathway;
  }
}

}  // namespace
}  // namespace sh
