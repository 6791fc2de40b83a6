// What a recording's tail claims, through the real binary: every reader (`info`, `replay`,
// `export`, `study-report`) refuses or flags a summary or footer that lies, with the same check;
// `replay` and `study-report --verify` compare the summary with the re-simulation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "steadyhand/replays/reader.hpp"
#include "support/lying_recordings.hpp"
#include "support/run_binary.hpp"
#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sh::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

void spit(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// The longest line of a command's output.
std::size_t longest_line(const std::string& text) {
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n = std::max(n, line.size());
  return n;
}

TEST(RecordingTailCommands, InfoReplayAndExportRefuseEveryLyingTail) {
  TempDir d;
  ASSERT_EQ(run("record --pathway 2 --duration 1 --out " + (d / "good.shr")).code, 0);
  const std::string good = read_file_bytes(d / "good.shr");
  for (const auto& [lie, name] : every_lie()) {
    const std::string bad = d / "bad.shr";
    spit(bad, lying_recording(good, lie));
    const Output info = run("info " + bad);
    EXPECT_EQ(info.code, 2) << name << "\n" << info.text;
    EXPECT_THAT(info.text, HasSubstr("status:      damaged tail")) << name;
    // The lie is not shown, and the summary's absence is not called a cut-off run.
    EXPECT_THAT(info.text, HasSubstr("summary:     none (the tail is damaged, below;")) << name;
    EXPECT_LT(longest_line(info.text), 400U) << name;
    const Output replay = run("replay " + bad);
    EXPECT_EQ(replay.code, 2) << name << "\n" << replay.text;
    EXPECT_THAT(replay.text, HasSubstr("corrupt at offset")) << name;
    const Output exported = run("export " + bad + " --csv " + (d / "bad.csv"));
    EXPECT_EQ(exported.code, 2) << name << "\n" << exported.text;
  }
}

TEST(RecordingTailCommands, ReplayRefusesASummaryThatDiffersFromTheReSimulation) {
  TempDir d;
  ASSERT_EQ(run("record --pathway 2 --duration 1 --out " + (d / "good.shr")).code, 0);
  EXPECT_EQ(run("replay " + (d / "good.shr")).code, 0);
  const std::string bad = d / "bad.shr";
  spit(bad, recording_with_another_contact(read_file_bytes(d / "good.shr")));
  EXPECT_EQ(run("info " + bad).code, 0);  // in range: only a re-simulation can tell
  const Output o = run("replay " + bad);
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_THAT(o.text, HasSubstr("replay: all 10 recorded state hashes match"));
  EXPECT_THAT(o.text, HasSubstr("steadyhand: error: " + bad +
                                ": the summary record differs from the re-simulation: contact_percent recorded "));
}

// A simulated study's five recordings, one of them replaced by `bytes`.
struct StudyWithOneRecording {
  TempDir d;
  fs::path runs = d.path / "study" / "runs";
  fs::path replaced;

  StudyWithOneRecording() {
    EXPECT_EQ(run("study --participants 1 --pathways 1 --seed 4 --out " + (d.path / "study").string()).code, 0);
    replaced = runs / "p1-w1-DFC6.shreplay";
  }
  std::string good() const { return read_file_bytes(replaced.string()); }
  Output report(const std::string& bytes, const std::string& extra = "") {
    spit(replaced, bytes);
    return run("study-report " + runs.string() + " --out " + (d.path / "report").string() + extra);
  }
  std::string row() const {
    std::istringstream in(slurp(d.path / "report" / "runs.csv"));
    for (std::string line; std::getline(in, line);)
      if (line.find("p1-w1-DFC6.shreplay") != std::string::npos) return line;
    return "";
  }
};

TEST(RecordingTailCommands, StudyReportListsEveryLyingRecordingAsDamaged) {
  StudyWithOneRecording s;
  const std::string good = s.good();
  ASSERT_THAT(s.report(good).text, HasSubstr("5 recordings (5 in the statistics)"));
  for (const auto& [lie, name] : every_lie()) {
    const Output o = s.report(lying_recording(good, lie));
    EXPECT_EQ(o.code, 0) << name << "\n" << o.text;
    EXPECT_THAT(o.text, HasSubstr("5 recordings (4 in the statistics)")) << name;
    EXPECT_THAT(s.row(), HasSubstr(",damaged,damaged tail at offset ")) << name;
    const std::string summary = slurp(s.d.path / "report" / "summary.json");
    EXPECT_THAT(summary, Not(HasSubstr("inf"))) << name;
    EXPECT_THAT(summary, Not(HasSubstr("nan"))) << name;
    // --verify lists it too: its summary is not believed, its valid chunks re-simulate.
    const Output v = s.report(lying_recording(good, lie), " --verify");
    EXPECT_EQ(v.code, 0) << name << "\n" << v.text;
    EXPECT_THAT(s.row(), HasSubstr(",damaged,")) << name;
  }
}

TEST(RecordingTailCommands, StudyReportVerifyRefusesASummaryThatDiffersFromTheReSimulation) {
  StudyWithOneRecording s;
  const std::string bad = recording_with_another_contact(s.good());
  EXPECT_EQ(s.report(bad).code, 0);  // without --verify the summary is all there is
  const Output v = s.report(bad, " --verify");
  EXPECT_EQ(v.code, 2) << v.text;
  EXPECT_THAT(v.text, HasSubstr(s.replaced.string() + ": the summary record differs from the re-simulation: "
                                                      "contact_percent recorded "));
  EXPECT_THAT(v.text, HasSubstr("1 of 5 recordings do not re-simulate to their hashes and summaries"));
}

}  // namespace
}  // namespace sh::test
