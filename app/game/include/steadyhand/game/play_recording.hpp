#pragma once
/// Recording the game's runs: every run of `steadyhand play` is written to
/// `<dir>/play-<YYYYmmdd-HHMMSS>-<pathway>-<METHOD>.shreplay`; a blind run is named `…-blind` (its
/// true method is in the file's header, never shown in the game).
///
/// With the haptic thread the recorder is the thread's TickSink: every tick's record goes from
/// the 1 kHz thread straight into the RecordingWriter's ring (kRingCapacity records, 32 s of
/// ticks), which the writer thread empties; no other thread carries it. A record the ring has no
/// room for (the writer stalled that long) is dropped and counted there and then, never waited
/// for. It leaves a gap: the recording then ends before it (a replay file never has a hole), at
/// the last keyframe tick before it (the only ticks before a gap whose state hash the session
/// computed), the file is renamed `…-incomplete.shreplay`, and the summary says so.
#include "steadyhand/devices/haptic/haptic_tick_record.hpp"
#include "steadyhand/devices/haptic/loop_timing.hpp"
#include "steadyhand/replays/writer.hpp"

#include <atomic>
#include <ctime>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sh {

/// "play-20240131-142501-s-curve-DFC6.shreplay": local time `t`, the pathway's name lower-cased
/// with every run of other characters than [a-z0-9] as one '-', and `method_label` (the method's
/// name, or "blind").
std::string play_recording_name(std::time_t t, const std::string& pathway_name, const std::string& method_label);

/// `dir/name`, or `dir/<stem>-2.shreplay`, -3 … when that (or its .partial) exists.
std::string unique_recording_path(const std::string& dir, const std::string& name);

/// What a finished recording holds.
struct RecordingSummary {
  std::string path;         ///< the file (renamed "-incomplete" when records were dropped)
  std::uint64_t ticks = 0;  ///< ticks in the file
  /// Ticks stepped but not in the file: dropped by a full ring, after that gap, or after the last
  /// keyframe before it.
  std::uint64_t dropped = 0;
  bool complete = true;          ///< every tick of the run is in the file
  std::string describe() const;  ///< one line: "recording PATH (N ticks)" or "recording INCOMPLETE: …"
};

/// The recording's summary of a haptic loop's timing (read after the thread has stopped):
/// its ticks, missed deadlines and lateness p99 and maximum in µs.
LoopTimingSummary loop_timing_summary(const LoopTiming& t, bool device_lost = false);

class PlayRecorder final : public TickSink {
 public:
  /// The writer's ring, records (2^15: 32 s at 1 kHz; the two queues it replaces, the haptic
  /// thread's and the writer's, held 2^14 each).
  static constexpr std::size_t kRingCapacity = 1u << 15;

  /// Creates `dir` (and parents) when missing and starts the recording of a session with `config`
  /// at `unique_recording_path(dir, play_recording_name(now, pathway name, method_label))`.
  /// InputError when the folder or the file cannot be created.
  PlayRecorder(const SessionConfig& config, const std::string& method_label, const std::string& dir,
               const std::string& device, std::vector<std::pair<std::string, double>> device_settings,
               std::time_t now = std::time(nullptr));
  /// Starts the recording at exactly `path` (its parent folder must exist; the experiment names
  /// its runs' files). InputError when the file (or its .partial) is already there or cannot be
  /// created.
  /// `run` goes into the header (format version 2: who, which run, the UTC start).
  /// `on_writer_wake` is a test hook (RecordingOptions::on_writer_wake): it stalls the writer.
  PlayRecorder(const SessionConfig& config, std::string path, const std::string& device,
               std::vector<std::pair<std::string, double>> device_settings, RunInfo run = {},
               std::function<void()> on_writer_wake = {});
  ~PlayRecorder() override;
  PlayRecorder(const PlayRecorder&) = delete;
  PlayRecorder& operator=(const PlayRecorder&) = delete;

  /// The haptic thread, every tick (HapticSettings::sink): the record into the writer's ring.
  /// Wait-free, noexcept, no allocation. A record the ring has no room for is dropped and counted,
  /// and so is every later one: the recording ends before the first.
  void on_tick(const HapticTickRecord& r) noexcept override;
  /// A tick stepped on this thread (stepped window mode, headless demo): waits for room in the
  /// writer rather than lose it. Not with on_tick(): a recording has one producer.
  void push_waiting(const TickRecord& r);
  /// Ticks lost so far (dropped by a full ring, or after that gap); any thread may read it.
  std::uint64_t ticks_lost() const noexcept { return lost_.load(std::memory_order_relaxed); }

  /// Writes the summary (when given; its utc_end set to now when empty) and the footer, and
  /// renames the file. The producer must have stopped (the haptic thread joined). InputError on an
  /// I/O error. `final_state_hash` is the session's state_hash() after its last tick: the
  /// recording keeps the hashes of keyframe ticks only (RecordingOptions::keyframe_hashes_only),
  /// and this one for its last tick. Without it, or when ticks were lost, the file ends at the
  /// last keyframe tick.
  RecordingSummary close(std::optional<RunSummary> summary = std::nullopt,
                         std::optional<std::uint64_t> final_state_hash = std::nullopt);

  const std::string& path() const noexcept { return path_; }
  /// The recording's keyframe interval: the producer's session hashes these ticks
  /// (Session::set_hash_interval), the only ones whose hash the recording keeps.
  std::uint32_t keyframe_interval() const noexcept { return writer_->keyframe_interval(); }

 private:
  // The producer's: a lost tick `tick` (the ring was full, or a tick before it was lost).
  void lose(std::uint64_t tick) noexcept;

  std::string path_;
  std::unique_ptr<RecordingWriter> writer_;
  // The producer's (the haptic thread, or the thread that steps); close() reads them after it.
  std::uint64_t next_tick_ = 0;
  bool gap_ = false;
  std::atomic<std::uint64_t> lost_{0};  // ticks not written: dropped by a full ring, or after it
  bool closed_ = false;
};

}  // namespace sh
