#include "steadyhand/replays/writer.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"

#include <chrono>
#include <span>
#include <system_error>
#include <thread>

namespace sh {

namespace {

// The options checked before anything is created on disk (a refused recording leaves no file),
// with the reader's limits: a configuration the reader would refuse is never written.
RecordingOptions checked(const SessionConfig& config, RecordingOptions o) {
  ReplayHeader h = o.header;
  h.config = config;
  h.format_version = kReplayFormatVersion;
  if (h.device_settings.size() > kReplayMaxDeviceSettings)
    throw InputError("recording: " + std::to_string(h.device_settings.size()) + " device settings, more than the " +
                     std::to_string(kReplayMaxDeviceSettings) + " a reader accepts");
  if (const std::size_t n = replay_header_json(h).size(); n > kReplayMaxConfigBytes)
    throw InputError("recording: the configuration is " + std::to_string(n) + " bytes of JSON, over the cap of " +
                     std::to_string(kReplayMaxConfigBytes) + " bytes a reader accepts");
  if (MaybeProblem e = run_info_error(h.run)) throw InputError("recording: " + e->message);
  if (h.ticks_per_chunk == 0 || h.ticks_per_chunk > kReplayMaxTicksPerChunk)
    throw InputError("recording: ticks per chunk (--chunk-ticks) must be in 1.." +
                     std::to_string(kReplayMaxTicksPerChunk));
  if (h.keyframe_interval == 0) throw InputError("recording: the keyframe interval (--keyframe-interval) must be >= 1");
  if (o.keyframe_hashes_only && h.ticks_per_chunk % h.keyframe_interval != 0)
    throw InputError("recording: with hashes at keyframes only, ticks per chunk (" + std::to_string(h.ticks_per_chunk) +
                     ") must be a multiple of the keyframe interval (" + std::to_string(h.keyframe_interval) + ")");
  SH_DEMAND(o.max_chunk_age_s > 0 && o.poll_interval_s > 0, "the chunk age and poll interval must be > 0");
  return o;
}

}  // namespace

RecordingWriter::RecordingWriter(const SessionConfig& config, RecordingOptions options)
    : opt_(checked(config, std::move(options))),
      file_(opt_.path, opt_.sync_chunks),
      ring_(opt_.writer_thread ? opt_.ring_capacity : 2) {
  ReplayHeader& h = opt_.header;
  h.config = config;
  h.format_version = kReplayFormatVersion;
  const std::string json = replay_header_json(h);
  try {
    file_.append(encode_file_header(h.program_version, static_cast<std::uint32_t>(json.size()), crc32c(json)) + json);
  } catch (const InputError&) {
    file_.discard();  // not even the header fits: no recording to keep
    throw;
  }
  bytes_written_ = file_.size();
  pending_.reserve(h.ticks_per_chunk);
  if (opt_.writer_thread) thread_ = std::thread([this] { run(); });
}

RecordingWriter::~RecordingWriter() {
  if (!opt_.writer_thread && !closed_) {
    // As the thread would on a destruction without close(): keep what was pushed (not after a
    // failed write, which the file was cut back from: nothing more is written).
    if (!failed()) drain_inline(true);
    return;
  }
  stop_thread();
}

bool RecordingWriter::in_order(const TickRecord& r) noexcept {
  if (gap_) return false;
  if (r.tick != next_tick_) {
    // A tick was lost before this one: end the recording here rather than leave a gap.
    gap_ = true;
    return false;
  }
  return true;
}

bool RecordingWriter::push(const TickRecord& r) noexcept {
  if (!opt_.writer_thread || !in_order(r)) return false;
  if (!ring_.push(r)) return false;
  ++next_tick_;
  return true;
}

bool RecordingWriter::push_waiting(const TickRecord& r) {
  if (!opt_.writer_thread) {
    if (failed() || !in_order(r)) return false;
    pending_.push_back(r);
    ++next_tick_;
    if (pending_.size() == opt_.header.ticks_per_chunk) drain_inline(false);
    return !failed();
  }
  while (!push(r)) {
    if (gap_ || failed()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void RecordingWriter::stop_thread() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

RecordingCutOff::RecordingCutOff(std::string cause, std::string partial_path, std::uint64_t ticks, std::uint64_t chunks)
    : InputError(cause + "; the recording stopped there, and its first " + std::to_string(ticks) + " ticks (" +
                 std::to_string(chunks) + " chunks) are kept in " + partial_path +
                 " (`steadyhand repair` makes a recording of them)"),
      cause_(one_line(cause)),
      partial_path_(std::move(partial_path)),
      ticks_(ticks),
      chunks_(chunks) {}

RecordingCutOff RecordingWriter::cut_off(const std::string& cause) const {
  return RecordingCutOff(cause, file_.partial_path(), ticks_written_.load(), chunks_written_.load());
}

void RecordingWriter::close(const std::optional<RunSummary>& summary, std::optional<std::uint64_t> final_state_hash) {
  if (closed_) return;
  closed_ = true;
  // Read by the writer thread's final flush, which stop_thread()'s lock orders after this.
  final_hash_ = final_state_hash;
  if (opt_.writer_thread)
    stop_thread();
  else if (!failed())
    drain_inline(true);
  // The writer thread's error: a user's (a full disk, a file that cannot be written) is said with
  // what was kept; the program's own (a broken precondition) stays the program's.
  if (error_) {
    try {
      std::rethrow_exception(error_);
    } catch (const InputError& e) {
      throw cut_off(e.what());
    } catch (const std::system_error& e) {
      throw cut_off(e.what());
    }
  }
  const std::uint64_t ticks = ticks_written_.load();
  // The summary record and the footer in one append: a crash leaves both or neither.
  std::string tail;
  if (summary) {
    const std::string json = run_summary_json(*summary);
    if (RunSummary back; parse_run_summary_json(json, back))
      throw InputError(file_.partial_path() + ": the run summary cannot be stored (a field out of range)");
    if (MaybeProblem e = run_summary_error(*summary, opt_.header.config, ticks))
      throw cut_off(file_.partial_path() + ": the run summary cannot be stored (" + e->message + ")");
    tail = encode_summary_record(chunk_index_, ticks, json);
  }
  tail += encode_footer(chunk_index_, ticks, last_hash_, tail.size());
  try {
    file_.append(tail);
  } catch (const InputError& e) {
    throw cut_off(e.what());
  }
  bytes_written_ = file_.size();
  file_.commit();
}

std::size_t RecordingWriter::closable() const noexcept {
  if (!opt_.keyframe_hashes_only) return pending_.size();
  std::size_t n = pending_.size();
  while (n > 0 && !is_keyframe_tick(pending_[n - 1].tick, opt_.header.keyframe_interval)) --n;
  return n;
}

void RecordingWriter::write_chunk(std::size_t n) {
  if (n == 0) return;
  const std::string chunk = encode_chunk(chunk_index_, std::span<const TickRecord>(pending_.data(), n),
                                         opt_.header.keyframe_interval, opt_.zstd_level);
  file_.append(chunk);
  ++chunk_index_;
  last_hash_ = pending_[n - 1].state_hash;
  ticks_written_.fetch_add(n, std::memory_order_release);
  bytes_written_.store(file_.size(), std::memory_order_release);
  chunks_written_.fetch_add(1, std::memory_order_release);
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
  pending_since_ = std::chrono::steady_clock::now();
}

void RecordingWriter::drain_and_write(bool final_flush) {
  TickRecord r;
  while (ring_.pop(r)) {
    if (pending_.empty()) pending_since_ = std::chrono::steady_clock::now();
    pending_.push_back(r);
    // A full chunk ends at a keyframe tick by itself (chunks start at a multiple of the interval).
    if (pending_.size() == opt_.header.ticks_per_chunk) write_chunk(pending_.size());
  }
  if (final_flush) {
    // The last tick's hash from close(); without it, only what ends at a keyframe is written.
    if (opt_.keyframe_hashes_only && final_hash_ && !pending_.empty()) pending_.back().state_hash = *final_hash_;
    write_chunk(opt_.keyframe_hashes_only && !final_hash_ ? closable() : pending_.size());
    return;
  }
  const auto age = std::chrono::duration<double>(std::chrono::steady_clock::now() - pending_since_).count();
  if (!pending_.empty() && age >= opt_.max_chunk_age_s) write_chunk(closable());
}

void RecordingWriter::drain_inline(bool final_flush) noexcept {
  try {
    // The ring stays empty (push() refuses every tick without the thread): pending_ holds them
    // all, and a chunk is cut when it is full, never by its age.
    if (final_flush)
      drain_and_write(true);
    else
      write_chunk(pending_.size());
  } catch (const std::exception&) {
    error_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
  }
}

void RecordingWriter::run() noexcept {
  const auto poll = std::chrono::duration<double>(opt_.poll_interval_s);
  try {
    for (;;) {
      bool stopping;
      {
        std::unique_lock<std::mutex> lk(mu_);
        cv_.wait_for(lk, poll, [this] { return stop_; });
        stopping = stop_;
      }
      if (opt_.on_writer_wake) opt_.on_writer_wake();
      drain_and_write(stopping);
      if (stopping) return;
    }
  } catch (const std::exception&) {
    // Writing stops; close() reports it. The .partial file keeps every chunk written before.
    error_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
  }
}

}  // namespace sh
