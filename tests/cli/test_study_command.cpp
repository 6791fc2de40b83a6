// `steadyhand study`: the same seed gives the same files byte for byte, whatever the number of
// jobs, and shards merged with study-merge give what one machine writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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

}  // namespace
