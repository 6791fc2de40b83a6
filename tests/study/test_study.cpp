// The study's orchestration: every combination once, randomised order per participant,
// the same rows whatever the number of threads or shards, and files that round-trip.
#include "steadyhand/study/study.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/rng.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

namespace sh {
namespace {

using ::testing::HasSubstr;

// A deterministic stand-in for one run, so the orchestration is tested apart from the simulation.
StudyResult fake_run(const StudyJob& j) {
  Rng r(Rng::derive(99, j.index));
  StudyResult s;
  s.completed = true;
  const double effect = static_cast<double>(static_cast<int>(j.method));
  s.mean_separation_mm = 0.2 + 0.3 * effect + 0.1 * r.normal();
  s.contact_percent = 80.0 - 12.0 * effect + 5.0 * r.normal();
  s.mean_power_mW = j.method == Method::UC ? 0.0 : -5.0 - r.uniform();
  s.energy_absorbed_mJ = -s.mean_power_mW * 30;
  s.completion_s = 30 + r.uniform();
  s.replay = "runs/p" + std::to_string(j.participant + 1) + ".shr";
  return s;
}

TEST(Study, EveryCombinationOnceWithARandomisedOrderPerParticipant) {
  StudyOptions o;
  const auto jobs = study_jobs(o);
  ASSERT_EQ(jobs.size(), 7u * 6u * 5u);
  std::set<std::tuple<int, int, int>> seen;
  for (const auto& j : jobs) seen.insert({j.participant, j.pathway, static_cast<int>(j.method)});
  EXPECT_EQ(seen.size(), jobs.size());
  // Each participant's orders are a permutation of 0..29, and participants differ.
  std::vector<int> first;
  for (int p = 0; p < 7; ++p) {
    std::set<int> orders;
    for (const auto& j : jobs)
      if (j.participant == p) orders.insert(j.order);
    EXPECT_EQ(orders.size(), 30u);
    EXPECT_EQ(*orders.rbegin(), 29);
    first.push_back(jobs[static_cast<std::size_t>(p * 30)].order);
  }
  EXPECT_GT(std::set<int>(first.begin(), first.end()).size(), 1u);
  EXPECT_EQ(study_jobs(o)[17].order, jobs[17].order);
}

TEST(Study, RowsDoNotDependOnTheNumberOfThreads) {
  StudyOptions o;
  o.participants = 3;
  o.jobs = 1;
  const std::string one = runs_csv(run_study(o, fake_run));
  o.jobs = 4;
  EXPECT_EQ(runs_csv(run_study(o, fake_run)), one);
}

TEST(Study, ShardsPartitionTheJobsAndMergeToTheWhole) {
  StudyOptions o;
  o.participants = 2;
  std::vector<StudyRow> merged;
  for (int i = 0; i < 3; ++i) {
    StudyOptions s = o;
    s.shard_index = i;
    s.shard_count = 3;
    const auto rows = run_study(s, fake_run);
    merged.insert(merged.end(), rows.begin(), rows.end());
  }
  std::sort(merged.begin(), merged.end(),
            [](const StudyRow& a, const StudyRow& b) { return a.job.index < b.job.index; });
  EXPECT_EQ(runs_csv(merged), runs_csv(run_study(o, fake_run)));
}

TEST(Study, RunsCsvRoundTripsExactly) {
  StudyOptions o;
  o.participants = 2;
  const auto rows = run_study(o, fake_run);
  const std::string csv = runs_csv(rows);
  EXPECT_EQ(runs_csv(parse_runs_csv(csv, "runs.csv")), csv);
  EXPECT_THAT([&] { parse_runs_csv("bad header\n", "x.csv"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("x.csv:1: not a runs.csv header")));
  EXPECT_THAT([&] { parse_runs_csv(csv.substr(0, csv.find('\n') + 1) + "1,2,DFC9,1,1,0,0,0,0,0,x\n", "x.csv"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("x.csv:2: column 3: unknown method 'DFC9'")));
}

TEST(Study, ReportHasThePapersTablesBesideOurs) {
  StudyOptions o;
  const auto rows = run_study(o, fake_run);
  const std::string md = report_md(o, rows, "calibrated on UC only");
  EXPECT_THAT(md, HasSubstr("## Table II"));
  EXPECT_THAT(md, HasSubstr("| UC | "));
  EXPECT_THAT(md, HasSubstr("(0.14)"));
  EXPECT_THAT(md, HasSubstr("(82.2)"));
  EXPECT_THAT(md, HasSubstr("## Table III"));
  EXPECT_THAT(md, HasSubstr("## Table IV"));
  EXPECT_THAT(md, HasSubstr("calibrated on UC only"));
  const std::string js = summary_json(o, rows);
  EXPECT_THAT(js, HasSubstr("\"anova\""));
  EXPECT_THAT(js, HasSubstr("\"tukey\""));
}

}  // namespace
}  // namespace sh
