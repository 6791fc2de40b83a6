// `steadyhand study`: the same seed gives the same files byte for byte, whatever the number of
// jobs, and shards merged with study-merge give what one machine writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/slurp.hpp"

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

int sh(const std::string& args) {
  const int st = std::system((std::string(STEADYHAND_BINARY) + " " + args + " >/dev/null 2>&1").c_str());
  return WEXITSTATUS(st);
}

using sh::test::slurp;

TEST(StudyCommand, SameSeedSameFilesWhateverTheJobsAndShards) {
  const fs::path dir = fs::temp_directory_path() / ("sh_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string common = " --participants 1 --pathways 1 --seed 5 ";
  ASSERT_EQ(sh("study" + common + "--jobs 1 --out " + (dir / "a").string()), 0);
  ASSERT_EQ(sh("study" + common + "--jobs 2 --out " + (dir / "b").string()), 0);
  ASSERT_EQ(sh("study" + common + "--shard 0/2 --out " + (dir / "s0").string()), 0);
  ASSERT_EQ(sh("study" + common + "--shard 1/2 --out " + (dir / "s1").string()), 0);
  ASSERT_EQ(sh("study-merge " + (dir / "s1").string() + " " + (dir / "s0").string() + " --out " + (dir / "m").string()),
            0);
  for (const char* f : {"runs.csv", "summary.json", "report.md", "separation.png", "contact.png"}) {
    const std::string a = slurp(dir / "a" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, slurp(dir / "b" / f)) << f << " differs with --jobs 2";
    EXPECT_EQ(a, slurp(dir / "m" / f)) << f << " differs after study-merge";
  }
  EXPECT_NE(slurp(dir / "s0" / "runs.csv"), slurp(dir / "s1" / "runs.csv"));
  // The recordings carry no wall-clock time: the same seed gives the same bytes.
  EXPECT_EQ(slurp(dir / "a" / "runs" / "p1-w1-DFC6.shreplay"), slurp(dir / "b" / "runs" / "p1-w1-DFC6.shreplay"));
  // Every run is recorded, and its recording replays with every hash matching.
  const fs::path rec = dir / "m" / "runs" / "p1-w1-DFC6.shreplay";
  ASSERT_TRUE(fs::exists(rec));
  EXPECT_THAT(slurp(dir / "a" / "runs.csv"), ::testing::HasSubstr("runs/p1-w1-DFC6.shreplay"));
  EXPECT_EQ(sh("replay " + rec.string()), 0);
  // A missing shard and a bad --shard are one-line errors.
  EXPECT_EQ(sh("study-merge " + (dir / "s0").string() + " --out " + (dir / "x").string()), 2);
  EXPECT_EQ(sh("study --shard 2/2 --out " + (dir / "x").string()), 2);
  fs::remove_all(dir);
}

// The options of issue 13: some methods, another population, a softer arm. Each lands in the
// study's files; a bad value is a one-line error and exit code 2.
TEST(StudyCommand, MethodsPopulationAndArmStiffnessLandInTheStudysFiles) {
  const fs::path dir = fs::temp_directory_path() / ("sh_study_opts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  { std::ofstream(dir / "pop.toml") << "progress_speed_mm_s = 20\n"; }
  ASSERT_EQ(sh("study --participants 1 --pathways 1 --methods DFC3T,UC --arm-stiffness 0.2 --population " +
               (dir / "pop.toml").string() + " --out " + (dir / "o").string()),
            0);
  const std::string csv = slurp(dir / "o" / "runs.csv");
  EXPECT_THAT(csv, ::testing::HasSubstr(",UC,"));
  EXPECT_THAT(csv, ::testing::HasSubstr(",DFC3T,"));
  EXPECT_THAT(csv, ::testing::Not(::testing::HasSubstr(",DFC6,")));
  EXPECT_THAT(slurp(dir / "o" / "study.json"), ::testing::HasSubstr("\"arm_stiffness_N_mm\": 0.2"));
  EXPECT_THAT(slurp(dir / "o" / "population.toml"),
              ::testing::HasSubstr("progress_speed_mm_s = { lo = 20, hi = 20, source = \"calibrated\""));
  EXPECT_EQ(sh("study --methods UC,DFC9 --out " + (dir / "x").string()), 2);
  EXPECT_EQ(sh("study --arm-stiffness 9 --out " + (dir / "x").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "x"));
  fs::remove_all(dir);
}

}  // namespace
