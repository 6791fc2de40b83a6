// The recording writer: round trip through a real file, allocation-free push, no gaps, and a
// recording cut off by a crash keeps every complete chunk.
#include "replay_test_support.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/replays/writer.hpp"
#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

namespace sh {
namespace {

RecordingOptions options(const std::string& path, std::uint32_t chunk = 1000) {
  RecordingOptions o;
  o.path = path;
  o.header.device = "synthetic";
  o.header.program_version = "test";
  o.header.ticks_per_chunk = chunk;
  return o;
}

SessionConfig any_config() {
  SessionConfig c;
  c.pathway.name = "straight";
  c.pathway.points = {Vec3(0, 0, 0), Vec3(40, 0, 0), Vec3(80, 0, 0), Vec3(120, 0, 0)};
  return c;
}

void push_all(RecordingWriter& w, std::uint64_t from, std::uint64_t to) {
  for (std::uint64_t k = from; k < to; ++k)
    while (!w.push(test::synthetic_record(k))) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(RecordingWriter, RoundTripsEveryTickThroughAFinishedFile) {
  test::TempDir dir;
  const std::string path = dir.file("a.shr");
  {
    RecordingWriter w(any_config(), options(path, 750));
    push_all(w, 0, 2500);
    w.close();
    EXPECT_EQ(w.chunks_written(), 4U);  // 750 + 750 + 750 + 250
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  const std::string bytes = read_file_bytes(path);
  const ReplayContents c = read_replay(bytes, path);
  EXPECT_TRUE(c.complete) << c.tail_message;
  EXPECT_EQ(c.tail_message, "");
  ASSERT_EQ(c.inputs.size(), 2500U);
  for (std::uint64_t k = 0; k < 2500; ++k)
    ASSERT_TRUE(test::same_input(c.inputs[k], test::synthetic_record(k).input)) << k;
  ASSERT_EQ(c.chunks.size(), 4U);
  EXPECT_EQ(c.chunks[3].first_tick, 2250U);
  EXPECT_EQ(c.keyframes.size(), 27U);  // every 100 ticks, and the chunk ends 749 and 2249
  EXPECT_EQ(c.tail.footer.final_hash, test::synthetic_record(2499).state_hash);
  EXPECT_EQ(c.header.device, "synthetic");
}

TEST(RecordingWriter, UnsyncedChunksWriteTheSameFileAsSyncedOnes) {
  // sync_chunks only decides when the bytes reach the disk, never which bytes.
  test::TempDir dir;
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    const std::string path = dir.file(k ? "unsynced.shr" : "synced.shr");
    RecordingOptions o = options(path, 500);
    o.sync_chunks = k == 0;
    RecordingWriter w(any_config(), o);
    push_all(w, 0, 1700);
    w.close();
    EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
    bytes[k] = read_file_bytes(path);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_TRUE(read_replay(bytes[1], "unsynced.shr").complete);
}

// A producer that hashes only the keyframe ticks (and gives the last tick's hash to close()):
// synthetic records whose hash is 0 elsewhere.
TickRecord keyframe_hashed(std::uint64_t k, std::uint32_t every) {
  TickRecord r = test::synthetic_record(k);
  if ((k + 1) % every != 0) r.state_hash = 0;
  return r;
}

TEST(RecordingWriter, HashesAtKeyframesOnlyWriteTheSameFileAsEveryTicksHashes) {
  test::TempDir dir;
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    const std::string path = dir.file(k ? "keyframes.shr" : "every.shr");
    RecordingOptions o = options(path, 500);
    o.keyframe_hashes_only = k == 1;
    RecordingWriter w(any_config(), o);
    for (std::uint64_t t = 0; t < 1730; ++t)
      ASSERT_TRUE(w.push_waiting(k ? keyframe_hashed(t, 100) : test::synthetic_record(t)));
    w.close(std::nullopt, test::synthetic_record(1729).state_hash);
    bytes[k] = read_file_bytes(path);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  const ReplayContents c = read_replay(bytes[1], "keyframes.shr");
  ASSERT_TRUE(c.complete) << c.tail_message;
  EXPECT_EQ(c.keyframes.back().tick, 1729U);
  EXPECT_EQ(c.keyframes.back().state_hash, test::synthetic_record(1729).state_hash);
  EXPECT_EQ(c.tail.footer.final_hash, test::synthetic_record(1729).state_hash);
}

TEST(RecordingWriter, HashesAtKeyframesOnlyEndEveryChunkAtAKeyframeTick) {
  // Chunks closed by age, many of them: each must still end where the producer hashed.
  test::TempDir dir;
  const std::string path = dir.file("aged.shr");
  RecordingOptions o = options(path, 1000);
  o.keyframe_hashes_only = true;
  o.max_chunk_age_s = 0.001;
  o.poll_interval_s = 0.001;
  RecordingWriter w(any_config(), o);
  for (std::uint64_t t = 0; t < 3050; ++t) {
    ASSERT_TRUE(w.push_waiting(keyframe_hashed(t, 100)));
    if (t % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // No final hash: the 50 ticks after the last keyframe tick are not written.
  w.close();
  const ReplayContents c = read_replay(read_file_bytes(path), path);
  ASSERT_TRUE(c.complete) << c.tail_message;
  EXPECT_GT(c.chunks.size(), 3U) << "closed by age";
  EXPECT_EQ(c.inputs.size(), 3000U);
  for (const ReplayChunkInfo& ch : c.chunks) EXPECT_EQ((ch.first_tick + ch.tick_count) % 100, 0U) << ch.index;
  for (const Keyframe& k : c.keyframes) EXPECT_EQ(k.state_hash, test::synthetic_record(k.tick).state_hash) << k.tick;
}

TEST(RecordingWriter, HashesAtKeyframesOnlyNeedChunksOfWholeIntervals) {
  test::TempDir dir;
  RecordingOptions o = options(dir.file("bad.shr"), 750);
  o.keyframe_hashes_only = true;
  try {
    RecordingWriter w(any_config(), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "recording: with hashes at keyframes only, ticks per chunk (750) must be a multiple of the keyframe "
                 "interval (100)");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.shr.partial")));
}

// Without the writer thread (the study's batch runs) the producer compresses each full chunk
// itself: the file is the one the thread writes (its chunks cut by ticks), with keyframe hashes.
TEST(RecordingWriter, WithoutAThreadTheProducerWritesTheSameFile) {
  test::TempDir dir;
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    const std::string path = dir.file(k ? "inline.shr" : "thread.shr");
    RecordingOptions o = options(path, 500);
    o.keyframe_hashes_only = true;
    o.writer_thread = k == 0;
    RecordingWriter w(any_config(), o);
    for (std::uint64_t t = 0; t < 1730; ++t) {
      ASSERT_TRUE(w.push_waiting(keyframe_hashed(t, 100))) << t;
      // The thread's chunks are on disk only when it has woken; the producer's at once.
      if (k == 1 && t == 999) {
        EXPECT_EQ(w.chunks_written(), 2U);
      }
    }
    EXPECT_FALSE(w.push_waiting(keyframe_hashed(1731, 100)));  // a gap: refused
    w.close(std::nullopt, test::synthetic_record(1729).state_hash);
    bytes[k] = read_file_bytes(path);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  const ReplayContents c = read_replay(bytes[1], "inline.shr");
  ASSERT_TRUE(c.complete) << c.tail_message;
  EXPECT_EQ(c.inputs.size(), 1730U);
  EXPECT_EQ(c.chunks.size(), 4U);
}

TEST(RecordingWriter, WithoutAThreadPushRefusesAndADestructionKeepsTheWholeIntervals) {
  test::TempDir dir;
  const std::string path = dir.file("cut.shr");
  {
    RecordingOptions o = options(path, 500);
    o.keyframe_hashes_only = true;
    o.writer_thread = false;
    RecordingWriter w(any_config(), o);
    EXPECT_FALSE(w.push(keyframe_hashed(0, 100)));  // push() is the 1 kHz thread's, with a writer thread
    for (std::uint64_t t = 0; t < 1250; ++t) ASSERT_TRUE(w.push_waiting(keyframe_hashed(t, 100)));
  }  // no close(): what a cut-off recording keeps
  EXPECT_FALSE(std::filesystem::exists(path));
  const ReplayContents c = read_replay(read_file_bytes(path + ".partial"), path + ".partial");
  EXPECT_FALSE(c.complete);
  EXPECT_EQ(c.inputs.size(), 1200U);  // up to the last keyframe tick (1199) whose hash is known
}

TEST(RecordingWriter, PushWaitingLosesNoTickThroughAFullRingAndRefusesAGap) {
  test::TempDir dir;
  const std::string path = dir.file("w.shr");
  RecordingOptions o = options(path, 500);
  o.ring_capacity = 64;  // far fewer than the ticks pushed: the producer must wait
  RecordingWriter w(any_config(), o);
  for (std::uint64_t k = 0; k < 3000; ++k) ASSERT_TRUE(w.push_waiting(test::synthetic_record(k))) << k;
  EXPECT_FALSE(w.push_waiting(test::synthetic_record(3001)));  // 3000 is missing: refused, no wait
  w.close();
  const ReplayContents c = read_replay(read_file_bytes(path), path);
  EXPECT_TRUE(c.complete);
  EXPECT_EQ(c.inputs.size(), 3000U);
}

TEST(RecordingWriter, PushNeitherAllocatesNorWaits) {
  test::TempDir dir;
  RecordingOptions o = options(dir.file("a.shr"));
  o.poll_interval_s = 30.0;  // the writer thread sleeps through the measurement
  RecordingWriter w(any_config(), o);
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 2000; ++k) recs.push_back(test::synthetic_record(k));
  test::start_counting_allocations();
  const auto t0 = std::chrono::steady_clock::now();
  bool all = true;
  for (const TickRecord& r : recs) all = w.push(r) && all;
  const auto t1 = std::chrono::steady_clock::now();
  const test::AllocationCount n = test::stop_counting_allocations();
  EXPECT_TRUE(all);
  EXPECT_EQ(n.operator_new, 0);
  // Not a benchmark: only that 2000 pushes did not wait for I/O (which would take > 1 s here).
  EXPECT_LT(std::chrono::duration<double>(t1 - t0).count(), 1.0);
  w.close();
  EXPECT_EQ(w.ticks_written(), 2000U);
}

TEST(RecordingWriter, RefusesAGapSoTheRecordingEndsBeforeTheFirstLostTick) {
  test::TempDir dir;
  const std::string path = dir.file("a.shr");
  RecordingWriter w(any_config(), options(path));
  EXPECT_TRUE(w.push(test::synthetic_record(0)));
  EXPECT_TRUE(w.push(test::synthetic_record(1)));
  EXPECT_FALSE(w.push(test::synthetic_record(3)));
  EXPECT_FALSE(w.push(test::synthetic_record(2)));  // too late: tick 3 was lost
  w.close();
  const std::string bytes = read_file_bytes(path);
  EXPECT_EQ(read_replay(bytes, path).inputs.size(), 2U);
}

TEST(RecordingWriter, RefusesToOverwriteAnEarlierCutOffRecording) {
  test::TempDir dir;
  const std::string path = dir.file("a.shr");
  { RecordingWriter w(any_config(), options(path)); }  // destroyed without close: left as .partial
  EXPECT_TRUE(std::filesystem::exists(path + ".partial"));
  try {
    RecordingWriter w(any_config(), options(path));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.shr.partial: already exists"), std::string::npos) << e.what();
  }
}

// A child process records and is killed (SIGKILL: no destructor, no flush) after three chunks
// reached the disk; the .partial file then holds every complete chunk and replays as a prefix.
TEST(RecordingWriter, ACrashKeepsEveryCompleteChunk) {
  test::TempDir dir;
  const std::string path = dir.file("crash.shr");
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(pipefd[0]);
    RecordingWriter w(any_config(), options(path, 500));
    push_all(w, 0, 1700);
    while (w.chunks_written() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const std::uint64_t written = w.ticks_written();
    if (::write(pipefd[1], &written, sizeof written) != sizeof written) ::_exit(3);
    ::kill(::getpid(), SIGKILL);
    ::_exit(4);
  }
  ::close(pipefd[1]);
  std::uint64_t written = 0;
  ASSERT_EQ(::read(pipefd[0], &written, sizeof written), static_cast<ssize_t>(sizeof written));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(std::filesystem::exists(path));
  const std::string bytes = read_file_bytes(path + ".partial");
  const ReplayContents c = read_replay(bytes, path + ".partial");
  EXPECT_FALSE(c.complete);
  EXPECT_GE(c.chunks.size(), 3U);
  EXPECT_GE(c.inputs.size(), written);
  EXPECT_EQ(c.inputs.size() % 500, 0U);  // whole chunks only
  for (std::uint64_t k = 0; k < c.inputs.size(); ++k)
    ASSERT_TRUE(test::same_input(c.inputs[k], test::synthetic_record(k).input)) << k;
  EXPECT_FALSE(c.tail_message.empty());  // cut off after a chunk, or inside the one being written
}

}  // namespace
}  // namespace sh
