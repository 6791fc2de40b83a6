// The game's recordings: their names, and that what the haptic thread's record queue carries
// becomes a file that replays with every hash matching — or, after a lost record, a file that
// says it is incomplete and ends before the gap.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/game/play_recording.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>

namespace sh {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "sh-play-rec-XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() { fs::remove_all(path); }
};

SessionConfig follower_config() {
  SessionOptions so;
  so.pathway = "2";
  return so.build();
}

// Steps `ticks` ticks with the follower and hands every record to the sink as the haptic thread
// does, except tick `skip` (as if the queue had been full).
void produce(Session& s, RecordQueueSink& sink, int ticks, std::uint64_t skip = ~0ULL) {
  FollowerInput next(FollowerSettings{}, s.config().seed);
  TickInput in;
  for (int i = 0; i < ticks; ++i) {
    next(s, in);
    const TickOutput& out = s.step(in);
    HapticTickRecord h;
    h.replay = make_tick_record(in, out);
    if (out.tick != skip) sink.on_tick(h);
  }
}

TEST(PlayRecording, NameCarriesTheLocalTimeThePathwayAndTheMethod) {
  ::setenv("TZ", "UTC", 1);
  ::tzset();
  const std::time_t t = 1706711101;  // 2024-01-31 14:25:01 UTC
  EXPECT_EQ(play_recording_name(t, "S-curve", "DFC6"), "play-20240131-142501-s-curve-DFC6.shreplay");
  EXPECT_EQ(play_recording_name(t, "  Big  Helix (3) ", "blind"), "play-20240131-142501-big-helix-3-blind.shreplay");
  EXPECT_EQ(play_recording_name(t, "***", "UC"), "play-20240131-142501-pathway-UC.shreplay");
}

TEST(PlayRecording, WithoutTheLastHashTheFileEndsAtTheLastKeyframeAndSaysSo) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  PlayRecorder rec(cfg, "DFC6", d.path.string(), "follower", {});
  s.set_hash_interval(rec.keyframe_interval());
  ASSERT_EQ(rec.keyframe_interval(), 100u);
  produce(s, *sink, 1234);
  const RecordingSummary sum = rec.close(sink.get());
  EXPECT_FALSE(sum.complete);
  EXPECT_EQ(sum.ticks, 1200u);
  EXPECT_EQ(sum.dropped, 34u);
  const ReplayOutcome r = replay_session(read_file_bytes(sum.path), sum.path);
  EXPECT_EQ(r.run.ticks, 1200u);
  EXPECT_EQ(r.mismatches, 0u);
}

TEST(PlayRecording, AnExistingFileIsNeverOverwritten) {
  TempDir d;
  const std::string n = "play-x-DFC6.shreplay";
  EXPECT_EQ(unique_recording_path(d.path.string(), n), (d.path / n).string());
  std::ofstream(d.path / n) << "x";
  EXPECT_EQ(unique_recording_path(d.path.string(), n), (d.path / "play-x-DFC6-2.shreplay").string());
  std::ofstream(d.path / "play-x-DFC6-2.shreplay.partial") << "x";
  EXPECT_EQ(unique_recording_path(d.path.string(), n), (d.path / "play-x-DFC6-3.shreplay").string());
}

TEST(PlayRecording, DrainedQueueRecordsReplayWithEveryHashMatching) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  const fs::path dir = d.path / "new" / "folder";  // created
  PlayRecorder rec(cfg, "DFC6", dir.string(), "follower", {{"speed_mm_s", 20.0}});
  EXPECT_EQ(fs::path(rec.path()).parent_path(), dir);
  // As the game does: the session hashes the recording's keyframe ticks only.
  s.set_hash_interval(rec.keyframe_interval());
  for (int frame = 0; frame < 5; ++frame) {
    produce(s, *sink, 700);
    rec.drain(*sink);
  }
  produce(s, *sink, 123);  // still queued when the run ends: close() takes it
  const RecordingSummary sum = rec.close(sink.get(), std::nullopt, s.state_hash());
  EXPECT_TRUE(sum.complete);
  EXPECT_EQ(sum.ticks, 3623u);
  EXPECT_EQ(sum.path, rec.path());
  const ReplayOutcome r = replay_session(read_file_bytes(sum.path), sum.path);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.run.ticks, 3623u);
  EXPECT_GT(r.hash_checks, 30u);
  EXPECT_EQ(r.mismatches, 0u);
  EXPECT_EQ(r.run.state_hash, s.state_hash());
  EXPECT_EQ(r.header.device, "follower");
}

TEST(PlayRecording, SaysItCameFromPlayWhenItStartedAndWhatItMeasured) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  PlayRecorder rec(cfg, "DFC6", d.path.string(), "follower", {}, std::time_t{1797267733});
  produce(s, *sink, 300);
  RunSummary summary = run_summary(run_result(s));
  summary.timing = LoopTimingSummary{300, 1, 20.5, 80.0, false};
  const RecordingSummary sum = rec.close(sink.get(), summary);
  ASSERT_TRUE(sum.complete);
  const RecordingMeta m = read_recording_meta(sum.path);
  EXPECT_EQ(m.header.run.origin, "play");
  EXPECT_EQ(m.header.run.utc_start, "2026-12-14T17:02:13Z");
  ASSERT_TRUE(m.summary.has_value());
  EXPECT_EQ(m.summary->ticks, 300u);
  EXPECT_EQ(m.summary->timing, summary.timing);
  EXPECT_EQ(m.summary->utc_end.size(), 20u);  // set at the close
}

TEST(PlayRecording, ALostRecordEndsTheFileBeforeTheGapAndSaysItIsIncomplete) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  PlayRecorder rec(cfg, "DFC6", d.path.string(), "follower", {});
  produce(s, *sink, 1000, 400);
  rec.drain(*sink);
  const RecordingSummary sum = rec.close(sink.get());
  EXPECT_FALSE(sum.complete);
  EXPECT_EQ(sum.ticks, 400u);
  EXPECT_EQ(sum.dropped, 600u);  // the lost tick and every one after it
  EXPECT_NE(sum.path.find("-incomplete.shreplay"), std::string::npos) << sum.path;
  EXPECT_FALSE(fs::exists(rec.path()));
  EXPECT_NE(sum.describe().find("INCOMPLETE"), std::string::npos);
  const ReplayOutcome r = replay_session(read_file_bytes(sum.path), sum.path);
  EXPECT_EQ(r.run.ticks, 400u);
  EXPECT_EQ(r.mismatches, 0u);
}

TEST(PlayRecording, AnExactPathIsWrittenAsGivenAndNeverOverAnotherFile) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  const std::string path = (d.path / "run-07.shreplay").string();
  PlayRecorder rec(cfg, path, "follower", {});
  EXPECT_EQ(rec.path(), path);
  produce(s, *sink, 300);
  const RecordingSummary sum = rec.close(sink.get());
  EXPECT_EQ(sum.path, path);
  EXPECT_EQ(replay_session(read_file_bytes(path), path).run.ticks, 300u);
  EXPECT_THROW(PlayRecorder(cfg, path, "follower", {}), InputError);
  std::ofstream(d.path / "cut.shreplay.partial") << "x";
  EXPECT_THROW(PlayRecorder(cfg, (d.path / "cut.shreplay").string(), "follower", {}), InputError);
}

// A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) fails a write past it as a full disk does.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) : old_signal_(std::signal(SIGXFSZ, SIG_IGN)) {
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit l = old_;
    l.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_signal_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit old_{};
  void (*old_signal_)(int);
};

TEST(PlayRecording, AFullDiskEndsTheRecordingWithAMessageKeepsWhatWasWrittenAndTheRunGoesOn) {
  TempDir d;
  const SessionConfig cfg = follower_config();
  Session s(cfg);
  auto sink = std::make_unique<RecordQueueSink>();
  const std::string path = (d.path / "full.shreplay").string();
  std::optional<FileSizeLimit> full(std::in_place, 100'000);  // about three chunks
  PlayRecorder rec(cfg, path, "follower", {});
  // 20 s of frames: the run goes on, and the frame's drain never waits for the stopped writer.
  for (int frame = 0; frame < 40; ++frame) {
    produce(s, *sink, 500);
    rec.drain(*sink);
  }
  std::string message;
  try {
    rec.close(sink.get());
    ADD_FAILURE() << "a recording past the file-size limit closed without an error";
  } catch (const InputError& e) {
    message = e.what();
  }
  full.reset();
  EXPECT_EQ(s.ticks(), 20'000u);
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(message, m, std::regex("first (\\d+) ticks \\((\\d+) chunks\\) are kept in (\\S+)")))
      << message;
  EXPECT_EQ(m[3].str(), path + ".partial");
  EXPECT_FALSE(fs::exists(path));
  // What was written is whole chunks, and it re-simulates with every hash matching.
  const std::uint64_t kept = std::stoull(m[1].str());
  EXPECT_GT(kept, 0u);
  const ReplayOutcome r = replay_session(read_file_bytes(path + ".partial"), path + ".partial");
  EXPECT_EQ(r.run.ticks, kept);
  EXPECT_EQ(r.mismatches, 0u);
  EXPECT_LE(fs::file_size(path + ".partial"), 100'000u);
}

TEST(PlayRecording, AFolderThatCannotBeCreatedIsAnError) {
  EXPECT_THROW(PlayRecorder(follower_config(), "DFC6", "/proc/no/such", "follower", {}), InputError);
}

}  // namespace
}  // namespace sh
