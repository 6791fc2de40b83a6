// The files a command writes, through the real binary: the output path is checked before any work
// starts, a temporary file does not outlive SIGTERM, and new files follow the umask.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/paths.hpp"
#include "support/run_binary.hpp"
#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace sh {
namespace {

using test::one_line_error;
using test::run;
namespace fs = std::filesystem;

using Dir = sh::test::TempDir;

bool has_temp_file(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

TEST(OutputPath, AFolderAnEmptyNameOrAMissingFolderIsAOneLineErrorBeforeAnyWork) {
  Dir d;
  const std::string dir = d / "folder";
  fs::create_directory(dir);
  // A day of simulation would take hours: each refusal comes before any.
  EXPECT_TRUE(one_line_error(run("record --duration 86400 --out " + dir), "--out: '" + dir + "' is a folder"));
  EXPECT_FALSE(fs::exists(dir + ".partial"));
  EXPECT_TRUE(one_line_error(run("record --duration 86400 --out ''"), "--out: an empty file name"));
  EXPECT_FALSE(fs::exists(".partial"));
  EXPECT_TRUE(one_line_error(run("record --duration 86400 --out " + dir + "/"), "is a folder"));
  EXPECT_TRUE(one_line_error(run("record --duration 86400 --out " + (d / "missing/a.shr")),
                             "the folder '" + (d / "missing") + "' does not exist"));
  ASSERT_EQ(run("record --duration 0.1 --out " + (d / "a.shr")).code, 0);
  EXPECT_TRUE(one_line_error(run("export " + (d / "a.shr") + " --csv " + dir), "--csv: '" + dir + "' is a folder"));
  EXPECT_TRUE(one_line_error(run("repair " + (d / "a.shr") + " --out ''"), "--out: an empty file name"));
  EXPECT_TRUE(one_line_error(run("snapshot --out " + dir), "--out: '" + dir + "' is a folder"));
  EXPECT_TRUE(one_line_error(run("trace --input x.csv --output ''"), "--output: an empty file name"));
}

// An empty folder name is refused by every command that writes a folder; `experiment` once took
// it for the current folder and wrote ./paper/<id> there.
TEST(OutputPath, AnEmptyFolderNameIsAOneLineErrorForEveryFolderCommand) {
  Dir d;
  const std::string protocol = std::string(test::source_dir()) + "/assets/protocols/paper.toml";
  EXPECT_TRUE(one_line_error(
      run("experiment --protocol " + protocol + " --participant-id P01 --enrolment 0 --dry-run --out ''"),
      "--out: '' is not a folder name"));
  EXPECT_FALSE(fs::exists("paper"));
  EXPECT_TRUE(one_line_error(run("study --participants 1 --pathways 1 --methods UC --out ''"), "--out"));
  EXPECT_TRUE(one_line_error(run("study-report " + d.path.string() + " --out ''"), "--out: '' is not a folder name"));
}

TEST(OutputPath, SigtermDuringExportLeavesNoTemporaryFile) {
  Dir d;
  const std::string rec = d / "long.shr";
  ASSERT_EQ(run("record --device scripted --duration 60 --out " + rec).code, 0);
  // The CSV and the HDF5 file (whose temporary HDF5 itself writes) alike.
  for (const auto& [option, name] : {std::pair{"--csv", "long.csv"}, std::pair{"--hdf5", "long.h5"}}) {
    SCOPED_TRACE(option);
    const std::string out = d / name;
    const pid_t pid = test::start({"export", rec, option, out});
    ASSERT_GE(pid, 0);
    // Wait for the temporary file to appear, then stop the export while it is being written.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!has_temp_file(d.path) && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    ASSERT_TRUE(has_temp_file(d.path)) << "the export never created its temporary file";
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
    EXPECT_FALSE(has_temp_file(d.path));
    EXPECT_FALSE(fs::exists(out));
  }
}

std::vector<std::string> temp_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

// An export that starts writing `out` and is left running: its pid, once its temporary exists.
pid_t start_export(const std::string& rec, const char* option, const std::string& out, const fs::path& dir) {
  const std::size_t before = temp_files(dir).size();
  const pid_t pid = test::start({"export", rec, option, out});
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (temp_files(dir).size() == before && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  return pid;
}

// kill -9 runs no handler: the temporary stays. The next export to the same file removes it (its
// process is gone), but never the temporary of an export still running.
TEST(OutputPath, TheNextExportRemovesTheTemporaryOfAnExportKilledOutrightNotOfOneRunning) {
  Dir d;
  const std::string rec = d / "long.shr", tiny = d / "tiny.shr";
  ASSERT_EQ(run("record --device scripted --duration 60 --out " + rec).code, 0);
  ASSERT_EQ(run("record --duration 0.1 --out " + tiny).code, 0);
  for (const auto& [option, name] : {std::pair{"--csv", "long.csv"}, std::pair{"--hdf5", "long.h5"}}) {
    SCOPED_TRACE(option);
    const std::string out = d / name;
    // An export to the file still running (stopped, so that it does not finish first) ...
    const pid_t live = start_export(rec, option, out, d.path);
    ASSERT_GT(live, 0);
    // Should an assertion end the test early, the stopped export does not outlive it.
    struct Reap {
      pid_t pid;
      bool done = false;
      ~Reap() {
        if (done) return;
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
      }
    } reap{live};
    ASSERT_EQ(::kill(live, SIGSTOP), 0);
    const std::vector<std::string> running = temp_files(d.path);
    ASSERT_EQ(running.size(), 1U);
    // ... and one killed outright.
    const pid_t killed = start_export(rec, option, out, d.path);
    ASSERT_GT(killed, 0);
    ASSERT_EQ(::kill(killed, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(killed, &status, 0), killed);
    const std::vector<std::string> both = temp_files(d.path);
    ASSERT_EQ(both.size(), 2U) << "kill -9 left no temporary: the test shows nothing";
    const std::string alive = running[0], left = both[0] == alive ? both[1] : both[0];

    const auto o = run("export " + tiny + " " + option + " " + out);
    EXPECT_EQ(o.code, 0) << o.text;
    EXPECT_FALSE(fs::exists(left)) << "the killed export's temporary is still there";
    EXPECT_TRUE(fs::exists(alive)) << "the running export's temporary was removed";
    EXPECT_TRUE(fs::exists(out));

    ASSERT_EQ(::kill(live, SIGTERM), 0);
    ASSERT_EQ(::kill(live, SIGCONT), 0);
    ASSERT_EQ(::waitpid(live, &status, 0), live);
    reap.done = true;
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
    EXPECT_FALSE(has_temp_file(d.path));
    fs::remove(out);
  }
}

TEST(OutputPath, WrittenFilesFollowTheUmask) {
  Dir d;
  const std::string rec = d / "a.shr";
  ASSERT_EQ(run("record --duration 0.1 --out " + rec).code, 0);
  const mode_t old = ::umask(027);
  const auto o = run("export " + rec + " --csv " + (d / "a.csv"));
  ::umask(old);
  ASSERT_EQ(o.code, 0) << o.text;
  struct stat st {};
  ASSERT_EQ(::stat((d / "a.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640U);
}

// `export REC --csv REC` replaced the recording with its own CSV (exit 0). No command writes over
// its own input, however the path is spelled: another name, a hard link.
TEST(OutputPath, NoCommandWritesOverItsOwnInput) {
  Dir d;
  const std::string rec = d / "a.shreplay";
  ASSERT_EQ(run("record --duration 0.2 --out " + rec).code, 0);
  const std::string bytes = test::slurp(rec);
  EXPECT_TRUE(one_line_error(run("export " + rec + " --csv " + rec), "--csv: '" + rec + "' is the input"));
  const std::string dotted = d.path.string() + "/./a.shreplay";
  EXPECT_TRUE(one_line_error(run("export " + rec + " --csv " + dotted), "is the input"));
  ASSERT_EQ(::link(rec.c_str(), (d / "link.shreplay").c_str()), 0);
  EXPECT_TRUE(one_line_error(run("export " + rec + " --csv " + (d / "link.shreplay")), "is the input"));
  EXPECT_EQ(test::slurp(rec), bytes);
  // trace's input CSV and parameters file, repair's recording (its --in-place is the exception).
  ASSERT_EQ(run("export " + rec + " --csv " + (d / "a.csv")).code, 0);
  EXPECT_TRUE(one_line_error(run("trace --input " + (d / "a.csv") + " --output " + (d / "a.csv")), "is the input"));
  EXPECT_TRUE(one_line_error(run("repair " + rec + " --out " + (d / "link.shreplay")), "is the input"));
  EXPECT_TRUE(one_line_error(run("record --pathway " + (d / "a.csv") + " --out " + (d / "a.csv")), "is the input"));
  EXPECT_FALSE(has_temp_file(d.path));
}

// An output derived from a recording (a CSV, a picture) never replaces another recording.
TEST(OutputPath, ADerivedOutputNeverReplacesARecording) {
  Dir d;
  const std::string a = d / "a.shreplay", b = d / "b.shreplay";
  ASSERT_EQ(run("record --duration 0.2 --out " + a).code, 0);
  ASSERT_EQ(run("record --duration 0.2 --seed 2 --out " + b).code, 0);
  const std::string bytes = test::slurp(b);
  EXPECT_TRUE(one_line_error(run("export " + a + " --csv " + b), "--csv: '" + b + "' is a recording"));
  EXPECT_TRUE(one_line_error(run("snapshot --out " + b), "--out: '" + b + "' is a recording"));
  EXPECT_EQ(test::slurp(b), bytes);
  // An earlier CSV of its own is replaced, as before.
  ASSERT_EQ(run("export " + a + " --csv " + (d / "a.csv")).code, 0);
  EXPECT_EQ(run("export " + b + " --csv " + (d / "a.csv")).code, 0);
}

}  // namespace
}  // namespace sh
