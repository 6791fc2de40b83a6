#pragma once
/// Recording the game's runs: every run of `steadyhand play` is written to
/// `<dir>/play-<YYYYmmdd-HHMMSS>-<pathway>-<METHOD>.shreplay`; a blind run is named `…-blind` (its
/// true method is in the file's header, never shown in the game).
///
/// With the haptic thread the records arrive through a RecordQueueSink (16 s of ticks) that the
/// main loop drains into the RecordingWriter once a frame. A record the sink had to drop (queue
/// full) leaves a gap: the recording then ends before it (a replay file never has a hole), at the
/// last keyframe tick before it (the only ticks before a gap whose state hash the session
/// computed), the file is renamed `…-incomplete.shreplay`, and the summary says so.
#include "steadyhand/devices/haptic/loop_timing.hpp"
#include "steadyhand/devices/haptic/record_queue_sink.hpp"
#include "steadyhand/replays/writer.hpp"

#include <ctime>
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
  /// Ticks stepped but not in the file: lost in the sink, after a gap, or after the last keyframe
  /// before it.
  std::uint64_t dropped = 0;
  bool complete = true;          ///< every tick of the run is in the file
  std::string describe() const;  ///< one line: "recording PATH (N ticks)" or "recording INCOMPLETE: …"
};

/// The recording's summary of a haptic loop's timing (read after the thread has stopped):
/// its ticks, missed deadlines and lateness p99 and maximum in µs.
LoopTimingSummary loop_timing_summary(const LoopTiming& t, bool device_lost = false);

class PlayRecorder {
 public:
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
  PlayRecorder(const SessionConfig& config, std::string path, const std::string& device,
               std::vector<std::pair<std::string, double>> device_settings, RunInfo run = {});
  ~PlayRecorder();
  PlayRecorder(const PlayRecorder&) = delete;
  PlayRecorder& operator=(const PlayRecorder&) = delete;

  /// Main thread, once a frame: moves every queued record into the writer. A record the writer
  /// has no room for yet is kept for the next call (nothing waits). noexcept.
  void drain(RecordQueueSink& sink) noexcept;
  /// A tick stepped on this thread (stepped window mode, headless demo): waits for room in the
  /// writer rather than lose it.
  void push_waiting(const TickRecord& r);

  /// Drains what is left (the haptic thread has stopped), writes the summary (when given; its
  /// utc_end set to now when empty) and the footer, and renames the file. `sink` (the haptic
  /// thread's, if any) is drained first and its dropped() count taken. InputError on an I/O error.
  /// `final_state_hash` is the session's state_hash() after its last tick: the recording keeps
  /// the hashes of keyframe ticks only (RecordingOptions::keyframe_hashes_only), and this one for
  /// its last tick. Without it, or when ticks were lost, the file ends at the last keyframe tick.
  RecordingSummary close(RecordQueueSink* sink = nullptr, std::optional<RunSummary> summary = std::nullopt,
                         std::optional<std::uint64_t> final_state_hash = std::nullopt);

  const std::string& path() const noexcept { return path_; }
  /// The recording's keyframe interval: the producer's session hashes these ticks
  /// (Session::set_hash_interval), the only ones whose hash the recording keeps.
  std::uint32_t keyframe_interval() const noexcept { return writer_->keyframe_interval(); }

 private:
  bool accept(const TickRecord& r) noexcept;

  std::string path_;
  std::unique_ptr<RecordingWriter> writer_;
  std::optional<TickRecord> held_;  // refused by a full writer ring; retried first
  std::uint64_t next_tick_ = 0;
  std::uint64_t lost_ = 0;  // ticks not written: dropped by the sink, or after a gap
  bool gap_ = false;
  bool closed_ = false;
};

}  // namespace sh
