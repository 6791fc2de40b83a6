#pragma once
/// Recording a session to a replay file. One producer thread calls push() once per stepped tick:
/// wait-free (a fixed number of steps, no lock, no allocation, no system call), so the game's
/// 1 kHz haptic thread calls it directly from its tick sink (PlayRecorder::on_tick, app/game);
/// a headless producer that may outrun the writer calls push_waiting(). A background thread takes
/// the records from the SPSC ring, compresses a chunk at most every `ticks_per_chunk` ticks or
/// `max_chunk_age_s` seconds, and appends it (fsync'ed) to "<path>.partial"; close() adds the
/// footer and renames the file to path. A crash keeps every complete chunk in the .partial file
/// (at most ~1 s of input lost).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/spsc_queue.hpp"
#include "steadyhand/replays/format.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/streaming_file.hpp"
#include "steadyhand/replays/summary.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sh {

/// The writer's error for a recording cut off part way (a full disk, a file that cannot be
/// written): what() is one line, the cause and what was kept, "CAUSE; the recording stopped there,
/// and its first N ticks (K chunks) are kept in PATH.partial (`steadyhand repair` makes a recording
/// of them)". The facts are kept apart too, for a caller that removes the .partial file (a study
/// that keeps nothing of a failed output folder) and so has to say what remains itself.
class RecordingCutOff : public InputError {
 public:
  RecordingCutOff(std::string cause, std::string partial_path, std::uint64_t ticks, std::uint64_t chunks);
  /// The error alone, e.g. "PATH.partial: write failed: No space left on device".
  const std::string& cause() const noexcept { return cause_; }
  /// The cut-off recording left on disk by the writer: "<path>.partial".
  const std::string& partial_path() const noexcept { return partial_path_; }
  /// Ticks in it (whole chunks only).
  std::uint64_t ticks() const noexcept { return ticks_; }
  /// Chunks in it.
  std::uint64_t chunks() const noexcept { return chunks_; }

 private:
  std::string cause_;
  std::string partial_path_;
  std::uint64_t ticks_ = 0;
  std::uint64_t chunks_ = 0;
};

struct RecordingOptions {
  /// The finished file; "<path>.partial" while recording.
  std::string path;
  /// The header's device, settings, program version, keyframe interval, chunk size and run
  /// information are taken from here (its config is replaced by the session's, its format
  /// version by kReplayFormatVersion: the writer writes the newest version only).
  ReplayHeader header;
  /// Records the ring holds (power of two): 8192 = 8 s at 1 kHz of slack for the writer thread.
  std::size_t ring_capacity = 8192;
  /// A chunk is written when it is this old even if not full, s (bounds the loss on a crash).
  double max_chunk_age_s = 1.0;
  /// How often the writer thread looks at the ring, s.
  double poll_interval_s = 0.02;
  /// zstd compression level.
  int zstd_level = 15;
  /// fdatasync every chunk (a crash loses at most max_chunk_age_s). False for batch jobs (the
  /// study) that re-run a run rather than recover it: only close() syncs, which saves one disk
  /// flush per chunk.
  bool sync_chunks = true;
  /// The producer computes the state hash only at keyframe ticks (is_keyframe_tick;
  /// TickRecord::state_hash is ignored at the others) and gives the last tick's to close():
  /// the writer then ends a chunk only at a keyframe tick, so that every hash the file holds is one
  /// the producer computed. A producer saves a hash a tick (the study and the game do: Session::
  /// set_hash_interval(keyframe_interval)). Needs ticks_per_chunk a multiple of the keyframe interval.
  bool keyframe_hashes_only = false;
  /// False for a batch producer that runs many recordings at once (the study): no writer thread;
  /// push_waiting() keeps the ticks and compresses each full chunk on the producer's thread, and
  /// close() writes the rest. Chunks are then cut by ticks only (max_chunk_age_s and the poll are
  /// unused), and the producer pays for compression instead of a thread per recording competing
  /// with the other producers for the cores. push() must not be used (it refuses every tick).
  bool writer_thread = true;
  /// Test hook: the writer thread calls it every time it wakes, before it takes the records from
  /// the ring (never on the producer's thread). A test blocks in it to stall the writer as a slow
  /// disk would. Empty: nothing is called.
  std::function<void()> on_writer_wake;
};

class RecordingWriter {
 public:
  /// Creates "<path>.partial", writes the header and starts the writer thread. Throws InputError
  /// naming the file or the option that is out of range.
  RecordingWriter(const SessionConfig& config, RecordingOptions options);
  /// Without close(): writes what was pushed and leaves the .partial file (a cut-off recording).
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Hands one tick over. Ticks must come in order from 0; false when the ring is full or the
  /// tick is not the next one. After a false, pushing the same tick again may succeed (a
  /// headless producer can wait); any later tick is refused, so that a recording never has a
  /// gap: it ends before the first lost tick. One producer thread (the one that pushes every
  /// tick). noexcept, wait-free, no allocation, no system call: the 1 kHz thread may call it.
  bool push(const TickRecord& r) noexcept;
  /// push() for a headless producer, which runs faster than the writer may: waits (1 ms sleeps)
  /// while the ring is full instead of losing the tick. False when the tick is refused for good
  /// (a gap) or the writer failed (close() then says why). Never on the 1 kHz thread. Without
  /// writer_thread, it writes a full chunk itself.
  bool push_waiting(const TickRecord& r);

  /// Writes the remaining ticks, then (with a summary) the summary record, then the footer, syncs
  /// and renames to path. Throws InputError on an I/O error, e.g. a full disk, whenever it came
  /// (the writer stops at the error; the message says how many ticks the .partial file keeps, in
  /// whole chunks, as a crash would leave it), or on a summary that cannot be stored (then nothing
  /// more is written).
  /// With keyframe_hashes_only, `final_state_hash` is the hash after the last pushed tick; without
  /// it, the ticks after the last keyframe tick are not written (their hash is unknown).
  void close(const std::optional<RunSummary>& summary = std::nullopt,
             std::optional<std::uint64_t> final_state_hash = std::nullopt);

  /// The header's keyframe interval (ticks): the ticks whose state hash the file keeps.
  std::uint32_t keyframe_interval() const noexcept { return opt_.header.keyframe_interval; }
  /// Ticks accepted by push().
  std::uint64_t ticks_pushed() const noexcept { return next_tick_; }
  /// Chunks on disk so far (written and synced).
  std::uint64_t chunks_written() const noexcept { return chunks_written_.load(std::memory_order_acquire); }
  /// Ticks on disk so far.
  std::uint64_t ticks_written() const noexcept { return ticks_written_.load(std::memory_order_acquire); }
  /// Bytes on disk so far.
  std::uint64_t bytes_written() const noexcept { return bytes_written_.load(std::memory_order_acquire); }
  const std::string& partial_path() const noexcept { return file_.partial_path(); }
  /// The writer thread hit an I/O error and stopped (close() throws it): stop waiting on push().
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }

 private:
  void run() noexcept;
  // The tick is the next one and no tick was lost before it (else the recording ends: gap_).
  bool in_order(const TickRecord& r) noexcept;
  void drain_and_write(bool final_flush);
  void write_chunk(std::size_t n);
  // Ticks of pending_ up to and including its last keyframe tick (all of them without the option).
  std::size_t closable() const noexcept;
  void stop_thread();
  // Without writer_thread: what the thread would do, on the caller's thread, its error kept.
  void drain_inline(bool final_flush) noexcept;
  // `cause` with what is on disk: the RecordingCutOff to throw.
  RecordingCutOff cut_off(const std::string& cause) const;

  RecordingOptions opt_;
  StreamingFile file_;
  SpscQueue<TickRecord> ring_;
  // Producer side only.
  std::uint64_t next_tick_ = 0;
  bool gap_ = false;
  // Writer thread side.
  std::vector<TickRecord> pending_;
  std::uint32_t chunk_index_ = 0;
  std::uint64_t last_hash_ = 0;
  std::chrono::steady_clock::time_point pending_since_;
  std::exception_ptr error_;  // what stopped the writer thread
  // Set by close() before the writer thread's final flush.
  std::optional<std::uint64_t> final_hash_;
  // Shared.
  std::atomic<std::uint64_t> chunks_written_{0};
  std::atomic<std::uint64_t> ticks_written_{0};
  std::atomic<std::uint64_t> bytes_written_{0};
  std::atomic<bool> failed_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool closed_ = false;
  std::thread thread_;
};

}  // namespace sh
