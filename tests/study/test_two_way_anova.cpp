// Two-way ANOVA against a published worked example and a small one computed by hand.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/study/stats.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace sh::stats {
namespace {

using Cells = std::vector<std::vector<std::vector<double>>>;

// P(F > f) for d1 = 2, in closed form: (1 + 2f/d2)^(−d2/2).
double upper_tail_d1_2(double f, double d2) { return std::pow(1.0 + 2.0 * f / d2, -0.5 * d2); }

// The error row: whether there is an interaction row, and the error's df and mean square.
void expect_error(const TwoWayAnova& t, bool interaction, double df, double ms) {
  EXPECT_EQ(t.has_interaction, interaction);
  EXPECT_EQ(t.df_error, df);
  EXPECT_NEAR(t.ms_error, ms, 1e-12 * ms);
}

// One effect's row: its df and F, tested against the error's df and mean square.
void expect_effect(const Anova& row, double df, double f, const TwoWayAnova& t) {
  EXPECT_EQ(row.df_between, df);
  EXPECT_NEAR(row.f, f, 1e-12 * f);
  EXPECT_EQ(row.df_within, t.df_error);
  EXPECT_EQ(row.ms_within, t.ms_error);
}

TEST(TwoWayAnova, ReplicatedDesignMatchesMontgomerysBatteryExample) {
  // Montgomery, Design and Analysis of Experiments, Example 5.1 (battery life, h): material type
  // (A, 3 levels) × temperature 15/70/125 °F (B, 3 levels), 4 replicates. The book's Table 5.5:
  // SS_A = 10683.72, SS_B = 39118.72, SS_AB = 9613.78, SS_E = 18230.75 on 2, 2, 4, 27 df;
  // F = 7.91, 28.97, 3.56; p = 0.0020, < 0.0001, 0.0186. Exactly (rational arithmetic):
  // MS_E = 72923/108, F_A = 576921/72923, F_B = 2112411/72923, F_AB = 259572/72923.
  const Cells cells = {
      {{130, 155, 74, 180}, {34, 40, 80, 75}, {20, 70, 82, 58}},
      {{150, 188, 159, 126}, {136, 122, 106, 115}, {25, 70, 58, 45}},
      {{138, 110, 168, 160}, {174, 120, 150, 139}, {96, 104, 82, 60}},
  };
  const TwoWayAnova t = two_way_anova(cells);
  expect_error(t, true, 27, 72923.0 / 108);
  expect_effect(t.a, 2, 576921.0 / 72923, t);
  expect_effect(t.b, 2, 2112411.0 / 72923, t);
  expect_effect(t.interaction, 4, 259572.0 / 72923, t);
  EXPECT_NEAR(t.a.ms_between * 2, 10683.72, 5e-3);
  EXPECT_NEAR(t.b.ms_between * 2, 39118.72, 5e-3);
  EXPECT_NEAR(t.interaction.ms_between * 4, 9613.78, 5e-3);
  // The book's p-values (4 decimals), and the closed form where d1 = 2.
  EXPECT_NEAR(t.a.p, 0.0020, 5e-5);
  EXPECT_NEAR(t.a.p, upper_tail_d1_2(t.a.f, 27), 1e-12);
  EXPECT_LT(t.b.p, 0.0001);
  EXPECT_NEAR(t.b.p, upper_tail_d1_2(t.b.f, 27), 1e-15);
  EXPECT_NEAR(t.interaction.p, 0.0186, 5e-5);
}

TEST(TwoWayAnova, OneValuePerCellIsTheAdditiveModel) {
  // 3 methods (A) × 4 participants (B), one value each:
  //   3 5 4 8 | row mean 5        grand mean 29/4; column means 6, 20/3, 6, 31/3
  //   6 7 5 10 | 7
  //   9 8 9 13 | 39/4
  // SS_A = 4·((5 − 29/4)² + (7 − 29/4)² + (39/4 − 29/4)²) = 4·91/8 = 91/2.
  // SS_B = 3·(2·(5/4)² + (7/12)² + (37/12)²) = 467/12.
  // SS_T = Σy² − 12·(29/4)² = 719 − 630.75 = 353/4, so SS_E = 353/4 − 91/2 − 467/12 = 23/6 on
  // (3 − 1)(4 − 1) = 6 df: MS_E = 23/36, F_A = (91/4)/(23/36) = 819/23, F_B = (467/36)/(23/36) = 467/23.
  const Cells cells = {{{3}, {5}, {4}, {8}}, {{6}, {7}, {5}, {10}}, {{9}, {8}, {9}, {13}}};
  const TwoWayAnova t = two_way_anova(cells);
  expect_error(t, false, 6, 23.0 / 36);
  expect_effect(t.a, 2, 819.0 / 23, t);
  expect_effect(t.b, 3, 467.0 / 23, t);
  // P(F(2, 6) > f) = (1 + f/3)^−3 = (69/888)³.
  EXPECT_NEAR(t.a.p, std::pow(69.0 / 888, 3), 1e-14);
  // P(F(3, 6) > f) = 1 − I_y(3/2, 3) with y = 3f/(6 + 3f), and for the integer b = 3,
  // I_y(3/2, 3) = y^(3/2)·(1 + (3/2)(1 − y) + (15/8)(1 − y)²).
  const double y = 3 * t.b.f / (6 + 3 * t.b.f);
  EXPECT_NEAR(t.b.p, 1 - std::pow(y, 1.5) * (1 + 1.5 * (1 - y) + 1.875 * (1 - y) * (1 - y)), 1e-12);
}

TEST(TwoWayAnova, AParticipantOffsetChangesOnlyTheParticipantRow) {
  Cells cells = {{{3, 4}, {5, 5.5}, {4, 3}}, {{6, 6.5}, {7, 8}, {5, 4}}};
  const TwoWayAnova before = two_way_anova(cells);
  for (auto& row : cells)
    for (double& v : row[1]) v += 100.0;  // participant 1 is slower at everything
  const TwoWayAnova after = two_way_anova(cells);
  EXPECT_NEAR(after.a.f, before.a.f, 1e-9);
  EXPECT_NEAR(after.interaction.f, before.interaction.f, 1e-9);
  EXPECT_NEAR(after.ms_error, before.ms_error, 1e-9);
  EXPECT_GT(after.b.f, 100 * before.b.f);
}

TEST(TwoWayAnova, NoErrorVarianceGivesAnInfiniteF) {
  // Exactly additive with no noise: the effects are certain.
  const TwoWayAnova t = two_way_anova({{{1}, {2}}, {{3}, {4}}});
  EXPECT_EQ(t.ms_error, 0.0);
  EXPECT_TRUE(std::isinf(t.a.f));
  EXPECT_EQ(t.a.p, 0.0);
}

TEST(TwoWayAnova, SaysWhyAnUnbalancedOrTooSmallLayoutCannotBeAnalysed) {
  // The design comes from the runs a user gave: the report asks first and says why.
  const auto why = [](const std::vector<std::vector<std::vector<double>>>& cells) {
    const MaybeProblem p = two_way_anova_problem(cells);
    return p ? p->message : std::string("(none)");
  };
  EXPECT_EQ(why({}), "needs >= 2 levels of each factor");
  EXPECT_EQ(why({{{1, 2}, {3, 4}}}), "needs >= 2 levels of each factor");    // one level of A
  EXPECT_EQ(why({{{1, 2}}, {{3, 4}}}), "needs >= 2 levels of each factor");  // one level of B
  EXPECT_EQ(why({{{1, 2}, {3, 4}}, {{5, 6}, {7}}}),
            "unbalanced (cells with different numbers of values)");                         // a cell short
  EXPECT_EQ(why({{{1}, {3}}, {{5}, {7}, {8}}}), "unbalanced (rows of different lengths)");  // a row long
  EXPECT_EQ(why({{{}, {}}, {{}, {}}}), "an empty cell");                                    // empty cells
  EXPECT_EQ(why({{{1}, {2}}, {{3}, {4}}}), "(none)");
}

TEST(TwoWayAnova, AnUnbalancedOrTooSmallLayoutIsABrokenPrecondition) {
  EXPECT_THROW(two_way_anova({}), ProgramError);
  EXPECT_THROW(two_way_anova({{{1, 2}, {3, 4}}}), ProgramError);
  EXPECT_THROW(two_way_anova({{{1, 2}}, {{3, 4}}}), ProgramError);
  EXPECT_THAT(
      [] {
        two_way_anova({{{1, 2}, {3, 4}}, {{5, 6}, {7}}});
      },
      ::testing::ThrowsMessage<ProgramError>(
          ::testing::StrEq("two_way_anova: unbalanced (cells with different numbers of values)")));
  EXPECT_THROW(two_way_anova({{{1}, {3}}, {{5}, {7}, {8}}}), ProgramError);
  EXPECT_THROW(two_way_anova({{{}, {}}, {{}, {}}}), ProgramError);
}

}  // namespace
}  // namespace sh::stats
