#include "steadyhand/replays/reader.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"

#include <cstring>

namespace sh {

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

ReplayReader::ReplayReader(std::string_view bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {
  header_end_ = pos_ = read_replay_header(bytes_, name_, header_);
  tail_.valid_end = tail_.chunks_end = header_end_;
}

void ReplayReader::stop(std::uint64_t at, Problem problem) {
  ended_ = true;
  tail_.problem = std::move(problem.message);
  tail_.problem_offset = at + problem.offset.value_or(0);
}

bool ReplayReader::next(DecodedChunk& out, ReplayChunkInfo* info) {
  if (ended_) return false;
  const std::uint64_t at = pos_;
  if (at == bytes_.size()) {
    ended_ = true;  // a clean end after a whole chunk: cut off, or repaired without a footer
    return false;
  }
  const std::string_view rest = bytes_.substr(at);
  if (rest.size() < kReplayRecordHeaderSize) {
    stop(at, {"truncated: " + std::to_string(rest.size()) + " bytes, too short for a chunk header", std::nullopt});
    return false;
  }
  if (std::memcmp(rest.data(), kFooterMagic, 4) == 0) return read_footer(at, rest);
  if (pending_summary_) return stop(at, {"expected the footer after the summary record", std::nullopt}), false;
  if (header_.format_version >= 2 && std::memcmp(rest.data(), kSummaryMagic, 4) == 0) return read_summary(at, rest);
  ReplayChunkHeader h{};
  if (MaybeProblem e = decode_chunk_header(rest, h)) return stop(at, std::move(*e)), false;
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
  if (rest.size() - kReplayRecordHeaderSize < h.compressed_length)
    return stop(at, {"truncated: the chunk's payload has " + std::to_string(rest.size() - kReplayRecordHeaderSize) +
                         " of " + std::to_string(h.compressed_length) + " bytes",
                     std::nullopt}),
           false;
  const std::string_view payload = rest.substr(kReplayRecordHeaderSize, h.compressed_length);
  if (MaybeProblem e = decode_chunk_payload(h, payload, out)) return stop(at, std::move(*e)), false;
  const std::uint64_t size = kReplayRecordHeaderSize + std::uint64_t{h.compressed_length};
  if (info) *info = {at, size, h.chunk_index, h.first_tick, h.tick_count, h.keyframe_count};
  pos_ = at + size;
  tail_.valid_end = tail_.chunks_end = pos_;
  ++tail_.chunks;
  tail_.ticks += h.tick_count;
  tail_.last_hash = out.keyframes.back().state_hash;
  return true;
}

// Always false (the footer ends the data), after checking it against the chunks and the summary.
bool ReplayReader::read_footer(std::uint64_t at, std::string_view rest) {
  ReplayFooter f{};
  if (MaybeProblem e = decode_footer(rest, f)) return stop(at, std::move(*e)), false;
  // Version 1 had no summary: the field was reserved, 0.
  if (header_.format_version < 2 && f.summary_size != 0)
    return stop(at, {"footer reserved fields are not zero", std::nullopt}), false;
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
  if (rest.size() > kReplayRecordHeaderSize)
    return stop(tail_.valid_end,
                {std::to_string(rest.size() - kReplayRecordHeaderSize) + " unexpected bytes after the footer",
                 std::nullopt}),
           false;
  ended_ = true;
  return false;
}

// Reads the summary record at `at`, then the footer that must follow it.
bool ReplayReader::read_summary(std::uint64_t at, std::string_view rest) {
  ReplaySummaryHeader h{};
  if (MaybeProblem e = decode_summary_header(rest, h)) return stop(at, std::move(*e)), false;
  if (h.chunk_count != tail_.chunks || h.tick_count != tail_.ticks)
    return stop(at, {"the summary record does not match the chunks before it", std::nullopt}), false;
  if (rest.size() - kReplayRecordHeaderSize < h.json_length)
    return stop(at, {"truncated: the summary has " + std::to_string(rest.size() - kReplayRecordHeaderSize) + " of " +
                         std::to_string(h.json_length) + " bytes",
                     std::nullopt}),
           false;
  const std::string_view json = rest.substr(kReplayRecordHeaderSize, h.json_length);
  if (crc32c(json) != h.json_crc) return stop(at, {"summary checksum mismatch", kReplayRecordHeaderSize}), false;
  RunSummary s;
  if (MaybeProblem e = parse_run_summary_json(json, s)) return stop(at, {e->message, kReplayRecordHeaderSize}), false;
  pending_summary_ = std::move(s);
  summary_size_ = kReplayRecordHeaderSize + std::uint64_t{h.json_length};
  pos_ = at + summary_size_;
  DecodedChunk unused;
  return next(unused, nullptr);
}

std::string ReplayReader::tail_message() const {
  if (!ended_ || complete()) return "";
  const std::string chunk = "chunk " + std::to_string(tail_.chunks);
  if (!tail_.problem.empty())
    return name_ + ": truncated at offset " + std::to_string(tail_.problem_offset) + " (" + chunk +
           "): " + tail_.problem;
  return name_ + ": no footer after " + std::to_string(tail_.chunks) + " chunks (offset " +
         std::to_string(tail_.valid_end) + "): the recording was cut off";
}

ReplayContents read_replay(std::string_view bytes, const std::string& name) {
  ReplayReader r(bytes, name);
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
