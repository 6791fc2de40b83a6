#include "steadyhand/replays/reader.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/replays/crc32c.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace sh {

namespace {
// A read that found fewer bytes than the file had when opened: cut, not corrupt.
constexpr const char* kShrankProblem = "the file shrank while it was read";
}  // namespace

ReplaySource ReplaySource::open(const std::string& path) {
  ReplaySource s;
  s.name_ = path;
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  s.fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (s.fd_ < 0) throw InputError(path, std::string("cannot open the replay (") + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(s.fd_, &st) != 0)
    throw InputError(path, std::string("cannot open the replay (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw InputError(path, std::string("not a regular file (") + file_kind_name(st.st_mode) + "): not a replay");
  s.size_ = static_cast<std::uint64_t>(st.st_size);
  return s;
}

ReplaySource ReplaySource::memory(std::string_view bytes) noexcept {
  ReplaySource s;
  s.memory_ = bytes;
  s.size_ = bytes.size();
  return s;
}

ReplaySource::ReplaySource(ReplaySource&& o) noexcept
    : name_(std::move(o.name_)),
      fd_(std::exchange(o.fd_, -1)),
      size_(o.size_),
      memory_(o.memory_),
      buffer_(std::move(o.buffer_)) {}

ReplaySource& ReplaySource::operator=(ReplaySource&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    name_ = std::move(o.name_);
    fd_ = std::exchange(o.fd_, -1);
    size_ = o.size_;
    memory_ = o.memory_;
    buffer_ = std::move(o.buffer_);
  }
  return *this;
}

ReplaySource::~ReplaySource() {
  if (fd_ >= 0) ::close(fd_);
}

std::string_view ReplaySource::read(std::uint64_t offset, std::size_t n) {
  if (offset >= size_) return {};
  n = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - offset));
  if (fd_ < 0) return memory_.substr(static_cast<std::size_t>(offset), n);
  buffer_.resize(n);
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, buffer_.data() + got, n - got, static_cast<off_t>(offset + got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InputError(name_, std::string("cannot read the replay (") + std::strerror(errno) + ")");
    if (r == 0) break;  // the file shrank since it was opened
    got += static_cast<std::size_t>(r);
  }
  return std::string_view(buffer_).substr(0, got);
}

std::uint64_t read_replay_header(std::string_view bytes, const std::string& name, ReplayHeader& out) {
  ReplayFileHeader fh{};
  if (MaybeProblem e = decode_file_header(bytes, fh)) throw InputError(name, 0, *e);
  const std::uint64_t end = kReplayFileHeaderSize + std::uint64_t{fh.config_length};
  if (bytes.size() < end)
    throw InputError::at_offset(name, kReplayFileHeaderSize,
                                "truncated inside the configuration (" +
                                    std::to_string(bytes.size() - kReplayFileHeaderSize) + " of " +
                                    std::to_string(fh.config_length) + " bytes)");
  const std::string_view json = bytes.substr(kReplayFileHeaderSize, fh.config_length);
  if (crc32c(json) != fh.config_crc)
    throw InputError::at_offset(name, kReplayFileHeaderSize, "configuration checksum mismatch");
  if (MaybeProblem e = parse_replay_header_json(json, out, fh.format_version))
    throw InputError(name, kReplayFileHeaderSize, *e);
  return end;
}

std::uint64_t read_replay_header(ReplaySource& source, const std::string& name, ReplayHeader& out) {
  // The fixed header says how long the configuration is (capped); read exactly that much more.
  ReplayFileHeader fh{};
  if (MaybeProblem e = decode_file_header(source.read(0, kReplayFileHeaderSize), fh)) throw InputError(name, 0, *e);
  return read_replay_header(source.read(0, kReplayFileHeaderSize + std::size_t{fh.config_length}), name, out);
}

ReplayReader::ReplayReader(ReplaySource source, std::string name) : source_(std::move(source)), name_(std::move(name)) {
  header_end_ = pos_ = read_replay_header(source_, name_, header_);
  tail_.valid_end = tail_.chunks_end = header_end_;
}

void ReplayReader::stop(std::uint64_t at, Problem problem) {
  ended_ = true;
  tail_.problem = std::move(problem.message);
  tail_.problem_offset = at + problem.offset.value_or(0);
}

bool ReplayReader::next(DecodedChunk& out, ReplayChunkInfo* info) { return advance(&out, info); }

bool ReplayReader::skip(ReplayChunkInfo* info) { return advance(nullptr, info); }

// Each record is read as its 40-byte header, then (a chunk, a summary) its capped payload: memory
// is bounded by one chunk whatever the file's size. Without `out` a chunk's payload is not read.
bool ReplayReader::advance(DecodedChunk* out, ReplayChunkInfo* info) {
  if (ended_) return false;
  const std::uint64_t at = pos_;
  const std::uint64_t left = source_.size() - std::min(at, source_.size());
  if (left == 0) {
    ended_ = true;  // a clean end after a whole chunk: cut off, or repaired without a footer
    return false;
  }
  if (left < kReplayRecordHeaderSize) {
    stop(at, {"truncated: " + std::to_string(left) + " bytes, too short for a chunk header", std::nullopt});
    return false;
  }
  const std::string_view head = source_.read(at, kReplayRecordHeaderSize);
  if (head.size() < kReplayRecordHeaderSize) return stop(at, {kShrankProblem, std::nullopt}), false;
  if (std::memcmp(head.data(), kFooterMagic, 4) == 0) return read_footer(at, head);
  if (pending_summary_) return stop(at, {"expected the footer after the summary record", std::nullopt}), false;
  if (header_.format_version >= 2 && std::memcmp(head.data(), kSummaryMagic, 4) == 0) return read_summary(at, head);
  return read_chunk(at, head, out, info);
}

bool ReplayReader::read_chunk(std::uint64_t at, std::string_view head, DecodedChunk* out, ReplayChunkInfo* info) {
  ReplayChunkHeader h{};
  if (MaybeProblem e = decode_chunk_header(head, h)) return stop(at, std::move(*e)), false;
  if (h.chunk_index != tail_.chunks)
    return stop(at, {"chunk index " + std::to_string(h.chunk_index) + " out of sequence (expected " +
                         std::to_string(tail_.chunks) + ")",
                     std::nullopt}),
           false;
  if (h.first_tick != tail_.ticks)
    return stop(at, {"first tick " + std::to_string(h.first_tick) + " out of sequence (expected " +
                         std::to_string(tail_.ticks) + ")",
                     std::nullopt}),
           false;
  const std::uint64_t left = source_.size() - at - kReplayRecordHeaderSize;
  if (left < h.compressed_length)
    return stop(at, {"truncated: the chunk's payload has " + std::to_string(left) + " of " +
                         std::to_string(h.compressed_length) + " bytes",
                     std::nullopt}),
           false;
  if (out) {
    const std::string_view payload = source_.read(at + kReplayRecordHeaderSize, h.compressed_length);
    if (MaybeProblem e = decode_chunk_payload(h, payload, *out, header_.format_version))
      return stop(at, std::move(*e)), false;
    tail_.last_hash = out->keyframes.back().state_hash;
  }
  // Skipped: only the last chunk's payload is decoded, for its final hash, when the footer comes.
  skipped_last_ = out ? std::nullopt : std::optional<std::pair<std::uint64_t, ReplayChunkHeader>>({at, h});
  const std::uint64_t size = kReplayRecordHeaderSize + std::uint64_t{h.compressed_length};
  if (info) *info = {at, size, h.chunk_index, h.first_tick, h.tick_count, h.keyframe_count};
  pos_ = at + size;
  tail_.valid_end = tail_.chunks_end = pos_;
  ++tail_.chunks;
  tail_.ticks += h.tick_count;
  return true;
}

// The state hash at the last tick of a skipped last chunk, from its payload; a payload that does
// not decode ends the valid data before that chunk.
bool ReplayReader::settle_last_hash() {
  if (!skipped_last_) return true;
  const auto [at, h] = *skipped_last_;
  skipped_last_.reset();
  DecodedChunk d;
  const std::string_view payload = source_.read(at + kReplayRecordHeaderSize, h.compressed_length);
  if (MaybeProblem e = decode_chunk_payload(h, payload, d, header_.format_version)) {
    --tail_.chunks;
    tail_.ticks -= h.tick_count;
    tail_.valid_end = tail_.chunks_end = at;
    return stop(at, std::move(*e)), false;
  }
  tail_.last_hash = d.keyframes.back().state_hash;
  return true;
}

// Always false (the footer ends the data), after checking it against the chunks and the summary.
bool ReplayReader::read_footer(std::uint64_t at, std::string_view head) {
  ReplayFooter f{};
  if (MaybeProblem e = decode_footer(head, f)) return stop(at, std::move(*e)), false;
  // Version 1 had no summary: the field was reserved, 0.
  if (header_.format_version < 2 && f.summary_size != 0)
    return stop(at, {"footer reserved fields are not zero", std::nullopt}), false;
  if (!settle_last_hash()) return false;
  if (f.chunk_count != tail_.chunks || f.tick_count != tail_.ticks || f.final_hash != tail_.last_hash)
    return stop(at, {"the footer does not match the chunks before it", std::nullopt}), false;
  if (f.summary_size != summary_size_)
    return stop(at, {"the footer's summary size " + std::to_string(f.summary_size) +
                         " does not match the summary record before it (" + std::to_string(summary_size_) + ")",
                     std::nullopt}),
           false;
  tail_.has_footer = true;
  tail_.footer = f;
  tail_.valid_end = at + kReplayRecordHeaderSize;
  summary_ = std::move(pending_summary_);
  pending_summary_.reset();
  if (source_.size() > tail_.valid_end)
    return stop(
               tail_.valid_end,
               {std::to_string(source_.size() - tail_.valid_end) + " unexpected bytes after the footer", std::nullopt}),
           false;
  ended_ = true;
  return false;
}

// Reads the summary record at `at`, then the footer that must follow it.
bool ReplayReader::read_summary(std::uint64_t at, std::string_view head) {
  ReplaySummaryHeader h{};
  if (MaybeProblem e = decode_summary_header(head, h)) return stop(at, std::move(*e)), false;
  if (h.chunk_count != tail_.chunks || h.tick_count != tail_.ticks)
    return stop(at, {"the summary record does not match the chunks before it", std::nullopt}), false;
  const std::uint64_t left = source_.size() - at - kReplayRecordHeaderSize;
  if (left < h.json_length)
    return stop(at, {"truncated: the summary has " + std::to_string(left) + " of " + std::to_string(h.json_length) +
                         " bytes",
                     std::nullopt}),
           false;
  const std::string_view json = source_.read(at + kReplayRecordHeaderSize, h.json_length);
  if (crc32c(json) != h.json_crc) return stop(at, {"summary checksum mismatch", kReplayRecordHeaderSize}), false;
  RunSummary s;
  if (MaybeProblem e = parse_run_summary_json(json, s)) return stop(at, {e->message, kReplayRecordHeaderSize}), false;
  if (MaybeProblem e = run_summary_error(s, header_.config, tail_.ticks))
    return stop(at, {e->message, kReplayRecordHeaderSize}), false;
  pending_summary_ = std::move(s);
  summary_size_ = kReplayRecordHeaderSize + std::uint64_t{h.json_length};
  pos_ = at + summary_size_;
  return advance(nullptr, nullptr);  // only the footer may follow
}

std::string ReplayReader::tail_message() const {
  if (!ended_ || complete()) return "";
  const std::string chunk = "chunk " + std::to_string(tail_.chunks);
  // The file ends too soon (cut while written or read) or its bytes do not check out: a checksum,
  // a sequence, a payload that does not decode, a footer that does not match are corruption.
  const bool cut = tail_.problem.rfind("truncated", 0) == 0 || tail_.problem == kShrankProblem;
  if (!tail_.problem.empty())
    return name_ + (cut ? ": truncated at offset " : ": corrupt at offset ") + std::to_string(tail_.problem_offset) +
           " (" + chunk + "): " + tail_.problem;
  return name_ + ": no footer after " + std::to_string(tail_.chunks) + " chunks (offset " +
         std::to_string(tail_.valid_end) + "): the recording was cut off";
}

ReplayContents read_replay(std::string_view bytes, const std::string& name) {
  return read_replay(ReplaySource::memory(bytes), name);
}

ReplayContents read_replay(ReplaySource source, const std::string& name) {
  ReplayReader r(std::move(source), name);
  ReplayContents c;
  c.header = r.header();
  DecodedChunk d;
  ReplayChunkInfo info;
  while (r.next(d, &info)) {
    c.inputs.insert(c.inputs.end(), d.inputs.begin(), d.inputs.end());
    c.keyframes.insert(c.keyframes.end(), d.keyframes.begin(), d.keyframes.end());
    c.chunks.push_back(info);
  }
  c.tail = r.tail();
  c.complete = r.complete();
  c.tail_message = r.tail_message();
  c.summary = r.summary();
  return c;
}

}  // namespace sh
