#include "steadyhand/replays/reader.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"

#include <cstring>

namespace sh {

ReplayReader::ReplayReader(std::string_view bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {
  ReplayFileHeader fh{};
  if (MaybeProblem e = decode_file_header(bytes_, fh)) throw InputError(name_, 0, *e);
  const std::uint64_t end = kReplayFileHeaderSize + std::uint64_t{fh.config_length};
  if (bytes_.size() < end)
    throw InputError::at_offset(name_, kReplayFileHeaderSize,
                                "truncated inside the configuration (" +
                                    std::to_string(bytes_.size() - kReplayFileHeaderSize) + " of " +
                                    std::to_string(fh.config_length) + " bytes)");
  const std::string_view json = bytes_.substr(kReplayFileHeaderSize, fh.config_length);
  if (crc32c(json) != fh.config_crc)
    throw InputError::at_offset(name_, kReplayFileHeaderSize, "configuration checksum mismatch");
  if (MaybeProblem e = parse_replay_header_json(json, header_)) throw InputError(name_, kReplayFileHeaderSize, *e);
  header_end_ = pos_ = end;
  tail_.valid_end = end;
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
  if (std::memcmp(rest.data(), kFooterMagic, 4) == 0) {
    ReplayFooter f{};
    if (MaybeProblem e = decode_footer(rest, f)) return stop(at, std::move(*e)), false;
    if (f.chunk_count != tail_.chunks || f.tick_count != tail_.ticks || f.final_hash != tail_.last_hash)
      return stop(at, {"the footer does not match the chunks before it", std::nullopt}), false;
    tail_.has_footer = true;
    tail_.footer = f;
    tail_.valid_end = at + kReplayRecordHeaderSize;
    if (rest.size() > kReplayRecordHeaderSize)
      return stop(tail_.valid_end,
                  {std::to_string(rest.size() - kReplayRecordHeaderSize) + " unexpected bytes after the footer",
                   std::nullopt}),
             false;
    ended_ = true;
    return false;
  }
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
  tail_.valid_end = pos_;
  ++tail_.chunks;
  tail_.ticks += h.tick_count;
  tail_.last_hash = out.keyframes.back().state_hash;
  return true;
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
  return c;
}

}  // namespace sh
