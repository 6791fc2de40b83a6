// `steadyhand record / replay / info / export / repair` through the real binary: exit codes,
// messages, and that a recording replays to the same metrics as `steadyhand run`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include "support/repair_commands.hpp"
#include "support/run_binary.hpp"
#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

// In the namespace of the test support (run, slurp, TempDir, the repair steps).
namespace sh::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using Dir = TempDir;

TEST(RecordCommand, AFollowerRecordingReplaysToTheMetricsOfRun) {
  Dir d;
  const Output rec =
      run("record --device follower --pathway 2 --method DFC6 --seed 3 --duration 2 --out " + (d / "a.shr"));
  ASSERT_EQ(rec.code, 0) << rec.text;
  EXPECT_THAT(rec.text, HasSubstr("record: 2000 ticks (2 s) of DFC6"));
  const Output rr = run("run --pathway 2 --method DFC6 --seed 3 --duration 2 --json");
  const Output rp = run("replay " + (d / "a.shr") + " --json");
  ASSERT_EQ(rp.code, 0) << rp.text;
  // The replay prints run's keys in run's order, then its own.
  const std::string run_keys = rr.text.substr(0, rr.text.rfind('\n', rr.text.size() - 2));
  EXPECT_EQ(rp.text.substr(0, run_keys.size()), run_keys);
  EXPECT_THAT(rp.text, HasSubstr("\"hash_checks\": 20,\n  \"diverged\": false"));
}

TEST(RecordCommand, HandleFollowerRecordsHandTargetsAndTheCounterfactualIsLabelled) {
  Dir d;
  ASSERT_EQ(run("record --device handle-follower --pathway 1 --method DFC6 --duration 1 --out " + (d / "h.shr")).code,
            0);
  const Output info = run("info " + (d / "h.shr"));
  EXPECT_EQ(info.code, 0) << info.text;
  EXPECT_THAT(info.text, HasSubstr("device:      handle-follower (hand-target)"));
  EXPECT_THAT(info.text, HasSubstr("chunks:      1 (up to 1000 ticks each), 10 keyframes"));
  EXPECT_THAT(info.text, HasSubstr("status:      complete"));
  const Output cf = run("replay " + (d / "h.shr") + " --method UC");
  EXPECT_EQ(cf.code, 0) << cf.text;
  EXPECT_THAT(cf.text, HasSubstr("replay: COUNTERFACTUAL: the inputs recorded with DFC6 replayed through UC"));
  const Output cfj = run("replay " + (d / "h.shr") + " --method UC --json");
  EXPECT_THAT(cfj.text, HasSubstr("\"method\": \"UC\""));
  EXPECT_THAT(cfj.text, HasSubstr("\"hash_checks\": 0"));
  EXPECT_THAT(cfj.text, HasSubstr("\"counterfactual\": true"));
}

TEST(RecordCommand, TheRecordingKeepsItsTangentModeAndInfoShowsIt) {
  Dir d;
  for (const char* mode : {"segment", "spline"}) {
    const std::string f = d / (std::string(mode) + ".shr");
    ASSERT_EQ(run("record --pathway 3 --method DFC3T --duration 1 --tangent " + std::string(mode) + " --out " + f).code,
              0);
    EXPECT_THAT(run("info " + f).text, HasSubstr(", seed 1, " + std::string(mode) + " tangent\n"));
    const Output rp = run("replay " + f);
    EXPECT_EQ(rp.code, 0) << rp.text;
  }
  // A recording made before the mode existed says nothing: the segment's tangent.
  EXPECT_THAT(run("info " + (std::string(sh::test::source_dir()) + "/replays/golden/handle-p3-FC6.shreplay")).text,
              HasSubstr(", segment tangent\n"));
}

TEST(RecordCommand, AScriptedParticipantRecordingReplaysWithEveryHashMatching) {
  Dir d;
  Output o =
      run("record --device scripted --participant 2 --pathway 3 --method DFC6 --duration 2 --out " + (d / "s.shr"));
  ASSERT_EQ(o.code, 0) << o.text;
  o = run("replay " + (d / "s.shr") + " --json");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("\"diverged\": false"));
  EXPECT_THAT(o.text, HasSubstr("\"ticks\": 2000"));
}

TEST(RecordCommand, ANodeThatIsNotARegularFileIsNeverTakenForTheOutput) {
  // As root, writing beside /dev/null and renaming over it replaced the node with a regular file.
  // A pipe stands in for the device here, so that a failure cannot harm the machine.
  Dir d;
  const std::string pipe = d / "pipe";
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  const Output o = run("record --duration 0.1 --out " + pipe);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr("'" + pipe + "' is not a regular file"));
  EXPECT_TRUE(fs::is_fifo(pipe));
  EXPECT_FALSE(fs::exists(pipe + ".partial"));
}

// `record --out EXISTING` replaced a recording without a word.
TEST(RecordCommand, AnExistingFileIsReplacedOnlyWithForce) {
  Dir d;
  const std::string f = d / "a.shreplay";
  ASSERT_EQ(run("record --duration 0.2 --out " + f).code, 0);
  const std::string first = slurp(f);
  EXPECT_TRUE(one_line_error(run("record --duration 0.2 --seed 9 --out " + f),
                             "--out: '" + f + "' exists (an earlier recording?): pass --force to replace it"));
  EXPECT_EQ(slurp(f), first);
  EXPECT_FALSE(fs::exists(f + ".partial"));
  ASSERT_EQ(run("record --duration 0.2 --seed 9 --force --out " + f).code, 0);
  EXPECT_NE(slurp(f), first);
  // repair writes a recording too: its FILE.repaired is not replaced without --force either.
  { std::ofstream(f + ".repaired") << "mine"; }
  EXPECT_TRUE(one_line_error(run("repair " + f), "pass --force to replace it"));
  EXPECT_EQ(slurp(f + ".repaired"), "mine");
}

// `record --duration 1e-9` wrote a recording of 0 ticks.
TEST(RecordCommand, ADurationShorterThanOneTickIsRefused) {
  Dir d;
  EXPECT_TRUE(one_line_error(run("record --duration 1e-9 --out " + (d / "a.shr")),
                             "--duration: 1e-09 s is shorter than one tick (0.001 s)"));
  EXPECT_TRUE(one_line_error(run("record --duration 0.0009 --out " + (d / "a.shr")), "shorter than one tick"));
  EXPECT_FALSE(fs::exists(d / "a.shr"));
  EXPECT_FALSE(fs::exists(d / "a.shr.partial"));
  ASSERT_EQ(run("record --duration 0.001 --out " + (d / "a.shr")).code, 0);
  EXPECT_THAT(run("info " + (d / "a.shr")).text, HasSubstr("1 ticks"));
}

// A record stopped by SIGTERM left a .partial that blocked the next record on that file. Now the
// signal stops the run at the next tick: the recording is closed whole and replays, no .partial
// stays, and the process still ends by the signal.
TEST(RecordCommand, SigtermClosesTheRecordingWhole) {
  Dir d;
  const std::string f = d / "long.shreplay";
  const pid_t pid = start({"record", "--duration", "86400", "--out", f});
  ASSERT_GE(pid, 0);
  // Wait until a few chunks are written, then stop it.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::error_code ec;
  while ((!fs::exists(f + ".partial") || fs::file_size(f + ".partial", ec) < 20000) &&
         std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_FALSE(fs::exists(f + ".partial"));
  EXPECT_EQ(run("info " + f).code, 0);
  EXPECT_EQ(run("replay " + f).code, 0);
}

// A .partial left by a crash (kill -9) is never discarded without --force, and the message says
// how to keep it; one that a live recording is writing is never taken, not even with --force.
TEST(RecordCommand, ACutOffPartialIsKeptUnlessForcedAndALiveOneIsNeverTaken) {
  Dir d;
  const std::string f = d / "a.shreplay", partial = f + ".partial";
  { std::ofstream(partial) << "cut off"; }
  EXPECT_TRUE(one_line_error(run("record --duration 0.2 --out " + f),
                             "`steadyhand repair " + partial + " --out " + f + "` keeps what it holds; --force"));
  EXPECT_EQ(slurp(partial), "cut off");
  const int fd = ::open(partial.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // as a recording writer holds it
  EXPECT_TRUE(one_line_error(run("record --duration 0.2 --force --out " + f), "another process is recording to it"));
  ::close(fd);
  EXPECT_EQ(slurp(partial), "cut off");
  ASSERT_EQ(run("record --duration 0.2 --force --out " + f).code, 0);
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_EQ(run("replay " + f).code, 0);
}

TEST(RecordCommand, UnknownAndPersonDrivenDevicesAreOneLineErrors) {
  Dir d;
  // Each refused before a file is made: the arguments and the message's telling part.
  const struct {
    const char* args;
    const char* says;
  } refused[] = {
      {"--device mouse",
       "steadyhand: error: --device 'mouse': record drives a simulated device (one of follower, handle-follower, "
       "scripted); a device with a person at it is played with `steadyhand play`\n"},
      {"--device trackball",
       "steadyhand: error: --device 'trackball': unknown device (expected one of follower, handle-follower, "
       "scripted)\n"},
      // A participant index that an int cannot hold is refused, not wrapped to another participant.
      {"--device scripted --participant 4294967296", "--participant"},
  };
  for (const auto& r : refused) {
    const Output o = run(std::string("record ") + r.args + " --duration 1 --out " + (d / "s.shr"));
    EXPECT_EQ(o.code, 2) << r.args;
    EXPECT_THAT(o.text, HasSubstr(r.says)) << r.args;
    EXPECT_FALSE(fs::exists(d / "s.shr")) << r.args;
  }
}

TEST(ReplayCommand, ACutOffFileIsReplayedAsFarAsItGoesThenRepaired) {
  Dir d;
  ASSERT_EQ(run("record --pathway 3 --duration 2.5 --out " + (d / "a.shr")).code, 0);
  std::string bytes = slurp(d / "a.shr");
  const std::string cut = d / "cut.shr";
  write_bytes(cut, bytes.substr(0, bytes.size() - 1000));
  const Output o = run("replay " + cut);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr("2000 of 2000 ticks"));
  EXPECT_THAT(o.text, HasSubstr("all 20 recorded state hashes match"));
  EXPECT_THAT(o.text, HasSubstr("steadyhand: error: " + cut + ": truncated at offset "));
  EXPECT_THAT(o.text, HasSubstr("(chunk 2): truncated: the chunk's payload has"));
  expect_info_of_damaged(cut, "status:      damaged tail");

  EXPECT_THAT(repair_to(cut, d / "fixed.shr"), HasSubstr("kept 2 chunks (2000 ticks)"));
  EXPECT_EQ(slurp(cut), bytes.substr(0, bytes.size() - 1000));  // the original is untouched
  const Output ok = run("replay " + (d / "fixed.shr"));
  EXPECT_EQ(ok.code, 0) << ok.text;
  // In place, then a second repair has nothing to do.
  EXPECT_EQ(run("repair --in-place " + cut).code, 0);
  EXPECT_EQ(slurp(cut), slurp(d / "fixed.shr"));
  EXPECT_THAT(run("repair --in-place " + cut).text, HasSubstr("is already complete"));
}

TEST(ReplayCommand, BadFilesAreOneLineErrorsNamingFileAndOffset) {
  Dir d;
  const std::string f = d / "bad.shr";
  std::ofstream(f, std::ios::binary) << "not a replay file at all, just some text";
  Output o = run("replay " + f);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.text, "steadyhand: error: " + f + ": offset 0: not a steadyhand replay (wrong magic bytes)\n");
  o = run("replay " + (d / "missing.shr"));
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr("missing.shr: cannot open"));
  std::ofstream(f, std::ios::binary) << "";
  o = run("info " + f);
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr(": offset 0: file too short"));
}

TEST(ReplayCommand, UntilStopsAtTheGivenTick) {
  Dir d;
  ASSERT_EQ(run("record --duration 1 --out " + (d / "a.shr")).code, 0);
  const Output o = run("replay " + (d / "a.shr") + " --until 250 --json");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("\"ticks\": 250,"));
  EXPECT_THAT(o.text, HasSubstr("\"hash_checks\": 2,"));
}

TEST(ExportCommand, WritesOneRowPerTickAtomically) {
  Dir d;
  ASSERT_EQ(run("record --duration 0.5 --out " + (d / "a.shr")).code, 0);
  const Output o = run("export " + (d / "a.shr") + " --csv " + (d / "a.csv"));
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string csv = slurp(d / "a.csv");
  EXPECT_EQ(
      csv.rfind("tick,t_s,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz,fx,fy,fz,mx,my,mz,separation_mm,contact,power_mW,"
                "ztx,zty,ztz,zrx,zry,zrz,work_mJ,stored_mJ,dissipated_mJ,progress,phase,state_hash\n0,0,",
                0),
      0U);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 501);
  EXPECT_THAT(csv, HasSubstr("\n499,0.499,"));
  // A bad input leaves no CSV behind.
  const Output bad = run("export " + (d / "nope.shr") + " --csv " + (d / "b.csv"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(d / "b.csv"));
}

TEST(ReplayCommand, RendersTheReplayOffScreenToPngFrames) {
  Dir d;
  const std::string golden = std::string(sh::test::source_dir()) + "/replays/golden/follower-p1-UC.shreplay";
  const Output o = run("replay " + golden + " --render " + (d / "frames") + " --fps 2 --size 320x180");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("rendered 6 frames"));
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", k);
    EXPECT_TRUE(fs::exists(d / "frames" + std::string(name))) << name;
  }
  EXPECT_EQ(run("replay " + golden + " --render " + (d / "f2") + " --size 10x10").code, 2);
}

}  // namespace
}  // namespace sh::test
