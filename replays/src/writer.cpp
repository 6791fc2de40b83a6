#include "steadyhand/replays/writer.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"

#include <chrono>
#include <thread>

namespace sh {

namespace {

// The options checked before anything is created on disk (a refused recording leaves no file),
// with the reader's limits: a configuration the reader would refuse is never written.
RecordingOptions checked(const SessionConfig& config, RecordingOptions o) {
  ReplayHeader h = o.header;
  h.config = config;
  h.format_version = kReplayFormatVersion;
  if (const std::size_t n = replay_header_json(h).size(); n > kReplayMaxConfigBytes)
    throw InputError("recording: the configuration is " + std::to_string(n) + " bytes of JSON, over the cap of " +
                     std::to_string(kReplayMaxConfigBytes) + " bytes a reader accepts");
  if (MaybeProblem e = run_info_error(h.run)) throw InputError("recording: " + e->message);
  if (h.ticks_per_chunk == 0 || h.ticks_per_chunk > kReplayMaxTicksPerChunk)
    throw InputError("recording: ticks per chunk must be in 1.." + std::to_string(kReplayMaxTicksPerChunk));
  if (h.keyframe_interval == 0) throw InputError("recording: the keyframe interval must be >= 1");
  if (!(o.max_chunk_age_s > 0) || !(o.poll_interval_s > 0))
    throw InputError("recording: the chunk age and poll interval must be > 0");
  return o;
}

}  // namespace

RecordingWriter::RecordingWriter(const SessionConfig& config, RecordingOptions options)
    : opt_(checked(config, std::move(options))), file_(opt_.path, opt_.sync_chunks), ring_(opt_.ring_capacity) {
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
  thread_ = std::thread([this] { run(); });
}

RecordingWriter::~RecordingWriter() { stop_thread(); }

bool RecordingWriter::push(const TickRecord& r) noexcept {
  if (gap_) return false;
  if (r.tick != next_tick_) {
    // A tick was lost before this one: end the recording here rather than leave a gap.
    gap_ = true;
    return false;
  }
  if (!ring_.push(r)) return false;
  ++next_tick_;
  return true;
}

bool RecordingWriter::push_waiting(const TickRecord& r) {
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

std::string RecordingWriter::kept() const {
  const std::uint64_t ticks = ticks_written_.load();
  return "; the recording stopped there, and its first " + std::to_string(ticks) + " ticks (" +
         std::to_string(chunks_written_.load()) + " chunks) are kept in " + file_.partial_path() +
         " (`steadyhand repair` makes a recording of them)";
}

void RecordingWriter::close(const std::optional<RunSummary>& summary) {
  if (closed_) return;
  closed_ = true;
  stop_thread();
  if (!error_.empty()) throw InputError(error_ + kept());
  const std::uint64_t ticks = ticks_written_.load();
  // The summary record and the footer in one append: a crash leaves both or neither.
  std::string tail;
  if (summary) {
    const std::string json = run_summary_json(*summary);
    if (RunSummary back; parse_run_summary_json(json, back))
      throw InputError(file_.partial_path() + ": the run summary cannot be stored (a field out of range)");
    tail = encode_summary_record(chunk_index_, ticks, json);
  }
  tail += encode_footer(chunk_index_, ticks, last_hash_, tail.size());
  try {
    file_.append(tail);
  } catch (const InputError& e) {
    throw InputError(e.what() + kept());
  }
  bytes_written_ = file_.size();
  file_.commit();
}

void RecordingWriter::write_chunk() {
  if (pending_.empty()) return;
  const std::string chunk = encode_chunk(chunk_index_, pending_, opt_.header.keyframe_interval, opt_.zstd_level);
  file_.append(chunk);
  ++chunk_index_;
  last_hash_ = pending_.back().state_hash;
  ticks_written_.fetch_add(pending_.size(), std::memory_order_release);
  bytes_written_.store(file_.size(), std::memory_order_release);
  chunks_written_.fetch_add(1, std::memory_order_release);
  pending_.clear();
}

void RecordingWriter::drain_and_write(bool final_flush) {
  TickRecord r;
  while (ring_.pop(r)) {
    if (pending_.empty()) pending_since_ = std::chrono::steady_clock::now();
    pending_.push_back(r);
    if (pending_.size() == opt_.header.ticks_per_chunk) write_chunk();
  }
  const auto age = std::chrono::duration<double>(std::chrono::steady_clock::now() - pending_since_).count();
  if (final_flush || (!pending_.empty() && age >= opt_.max_chunk_age_s)) write_chunk();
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
      drain_and_write(stopping);
      if (stopping) return;
    }
  } catch (const std::exception& e) {
    // Writing stops; close() reports it. The .partial file keeps every chunk written before.
    error_ = e.what();
    failed_.store(true, std::memory_order_release);
  }
}

}  // namespace sh
