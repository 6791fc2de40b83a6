// A full disk while recording (issue 14, failure 9): a real ENOSPC, from a 256 KiB tmpfs mounted
// in a private user and mount namespace (`unshare -rm`; the test is skipped where that is not
// allowed). The recording ends with one line that says what was kept, and what was kept is whole
// chunks that `repair` turns into a recording that replays; a study, which keeps nothing of a
// failed folder, says so instead.
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include "support/repair_commands.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace sh {
namespace {

namespace fs = std::filesystem;
using test::Output;
using test::run;

// Runs the shell `prelude`, then `command` (a steadyhand command line), where FULL is a folder on a
// 256 KiB tmpfs, inside a new namespace; then copies FULL's files into `keep`. The output and the
// exit code are the command's.
Output on_a_small_disk(const test::TempDir& d, const std::string& prelude, const std::string& command,
                       const std::string& keep) {
  const std::string mnt = d / "mnt";
  fs::create_directories(mnt);
  fs::create_directories(keep);
  const auto in_full = [&](std::string s) {
    for (std::size_t at; (at = s.find("FULL")) != std::string::npos;) s.replace(at, 4, mnt);
    return s;
  };
  const std::string script = "mount -t tmpfs -o size=256k tmpfs '" + mnt + "' || exit 77; " + in_full(prelude) + " " +
                             sh::test::binary_path() + " " + in_full(command) + " 2>&1; rc=\\$?; cp -a '" + mnt +
                             "'/. '" + keep + "'/; exit \\$rc";
  return test::shell("unshare -rm sh -c \"" + script + "\"");
}

TEST(DiskFull, RecordOnAFullDiskStopsWithOneLineAndKeepsWholeChunksThatRepairRecovers) {
  test::TempDir d;
  const std::string keep = d / "kept";
  const Output o = on_a_small_disk(d, "", "record --pathway 1 --duration 60 --out FULL/r.shreplay", keep);
  if (o.code == 77 || o.text.find("unshare") != std::string::npos) GTEST_SKIP() << "no private mount here: " << o.text;
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
  EXPECT_NE(o.text.find("No space left on device"), std::string::npos) << o.text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex("first (\\d+) ticks \\((\\d+) chunks\\) are kept in"))) << o.text;
  const std::string ticks = m[1].str();
  EXPECT_GT(std::stoull(ticks), 0u);
  EXPECT_FALSE(fs::exists(keep + "/r.shreplay"));
  const std::string partial = keep + "/r.shreplay.partial";
  ASSERT_TRUE(fs::exists(partial));
  const Output info = run("info " + partial);
  EXPECT_NE(info.text.find(ticks + " ticks"), std::string::npos) << info.text;
  const std::string fixed = d / "fixed.shreplay";
  test::repair_to(partial, fixed);
  const Output replay = run("replay " + fixed);
  EXPECT_EQ(replay.code, 0) << replay.text;
  EXPECT_NE(replay.text.find(ticks + " ticks"), std::string::npos) << replay.text;
}

TEST(DiskFull, ADiskTooFullForTheHeaderLeavesNoFile) {
  test::TempDir d;
  const std::string keep = d / "kept";
  // Fill the disk first, then ask for a recording on it.
  const Output o = on_a_small_disk(d, "dd if=/dev/zero of=FULL/filler bs=1k count=300 2>/dev/null;",
                                   "record --pathway 1 --duration 5 --out FULL/r.shreplay", keep);
  if (o.code == 77 || o.text.find("unshare") != std::string::npos) GTEST_SKIP() << "no private mount here: " << o.text;
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("No space left on device"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(keep + "/r.shreplay"));
  EXPECT_FALSE(fs::exists(keep + "/r.shreplay.partial"));
}

// A study builds its folder under OUT.partial and removes it on an error: the recording writer's
// "are kept in" would name a file that is gone. The one line says what remains instead: nothing of
// the study, the earlier folder at --out as it was.
TEST(DiskFull, AStudyOnAFullDiskSaysItKeptNothingAndLeavesTheEarlierFolder) {
  test::TempDir d;
  const std::string keep = d / "kept";
  const Output o =
      on_a_small_disk(d, "mkdir FULL/s && echo earlier > FULL/s/note.txt;",
                      "study --participants 2 --pathways 6 --methods UC,DFC6 --jobs 1 --force --out FULL/s", keep);
  if (o.code == 77 || o.text.find("unshare") != std::string::npos) GTEST_SKIP() << "no private mount here: " << o.text;
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
  EXPECT_NE(o.text.find("No space left on device"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("are kept in"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("the study stopped there and kept nothing"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("s' is as it was"), std::string::npos) << o.text;
  // What the line says, on the disk: no partial folder, the earlier folder alone as it was.
  EXPECT_FALSE(fs::exists(keep + "/s.partial"));
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(keep)) left.push_back(fs::relative(e.path(), keep).string());
  EXPECT_EQ(left, (std::vector<std::string>{"s", "s/note.txt"}));
  std::ifstream note(keep + "/s/note.txt");
  std::string word;
  note >> word;
  EXPECT_EQ(word, "earlier");
}

// Without an earlier folder, the line says that none was made, and none is.
TEST(DiskFull, AStudyOnAFullDiskWithoutAnEarlierFolderSaysNoneWasMade) {
  test::TempDir d;
  const std::string keep = d / "kept";
  const Output o =
      on_a_small_disk(d, "", "study --participants 2 --pathways 6 --methods UC,DFC6 --jobs 1 --out FULL/s", keep);
  if (o.code == 77 || o.text.find("unshare") != std::string::npos) GTEST_SKIP() << "no private mount here: " << o.text;
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_EQ(o.text.find("are kept in"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("kept nothing"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("s' was made"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::is_empty(keep));
}

}  // namespace
}  // namespace sh
