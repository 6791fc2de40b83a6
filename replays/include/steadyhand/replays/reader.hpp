#pragma once
/// Reading a replay file chunk by chunk. The reader accepts the longest valid prefix: a header
/// that does not check out is an error (InputError); a chunk that does not (truncated, corrupted,
/// out of sequence) ends the valid data there, and tail() says where and why. Memory use is
/// bounded by one chunk (kReplayMaxTicksPerChunk ticks) whatever the file says.
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/replays/format.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/summary.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sh {

/// Where a chunk lies in the file.
struct ReplayChunkInfo {
  std::uint64_t offset = 0;  ///< of its 40-byte header
  std::uint64_t size = 0;    ///< header + compressed payload, bytes
  std::uint32_t index = 0;
  std::uint64_t first_tick = 0;
  std::uint32_t tick_count = 0;
  std::uint32_t keyframe_count = 0;
};

/// How the valid data ends.
struct ReplayTail {
  bool has_footer = false;
  ReplayFooter footer{};
  /// Offset just past the last valid chunk (or the footer): the valid prefix is [0, valid_end).
  std::uint64_t valid_end = 0;
  /// Offset just past the last valid chunk (== valid_end unless a footer was read): where a
  /// repaired file puts its summary record and footer.
  std::uint64_t chunks_end = 0;
  /// Valid chunks and the ticks they hold.
  std::uint32_t chunks = 0;
  std::uint64_t ticks = 0;
  /// The state hash at the last tick read (0 before any).
  std::uint64_t last_hash = 0;
  /// Why the data ends before the end of the file ("" when it ends at a chunk or the footer).
  std::string problem;
  /// Offset of the problem (== valid_end).
  std::uint64_t problem_offset = 0;
};

/// The whole replay file at `path` in memory (tests and small tools; the commands stream it
/// through ReplaySource instead). Throws InputError ("FILE: problem") when it cannot, or when it is
/// larger than 2 GiB.
inline std::string read_file_bytes(const std::string& path) {
  return read_text_file(path, std::size_t{2} << 30, "the replay");
}

/// The bytes a reader reads, piece by piece: a regular file read with pread (memory bounded by the
/// largest piece asked for, one chunk), or bytes in memory (tests, the fuzzer). Move-only.
class ReplaySource {
 public:
  /// Opens the file at `path`. Throws InputError "FILE: cannot open the replay (reason)", or
  /// "FILE: not a regular file (…)" at once for a folder, a device or a FIFO (never read).
  static ReplaySource open(const std::string& path);
  /// Bytes the caller keeps alive while the source lives.
  static ReplaySource memory(std::string_view bytes) noexcept;

  ReplaySource(ReplaySource&& o) noexcept;
  ReplaySource& operator=(ReplaySource&& o) noexcept;
  ReplaySource(const ReplaySource&) = delete;
  ReplaySource& operator=(const ReplaySource&) = delete;
  ~ReplaySource();

  /// The file's size, bytes (at open).
  std::uint64_t size() const noexcept { return size_; }
  /// Bytes [offset, offset + n), fewer at the end of the file; valid until the next read. Throws
  /// InputError "FILE: cannot read the replay (reason)" on a read error.
  std::string_view read(std::uint64_t offset, std::size_t n);

 private:
  ReplaySource() = default;

  std::string name_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string_view memory_;
  std::string buffer_;
};

class ReplayReader {
 public:
  /// Checks the fixed header and parses the configuration read from `source`. Throws InputError
  /// "NAME: offset N: problem".
  ReplayReader(ReplaySource source, std::string name);
  /// The same over `bytes` (the whole file, kept by the caller while the reader lives).
  ReplayReader(std::string_view bytes, std::string name) : ReplayReader(ReplaySource::memory(bytes), std::move(name)) {}

  const ReplayHeader& header() const noexcept { return header_; }
  /// Offset of the first chunk.
  std::uint64_t header_end() const noexcept { return header_end_; }
  const std::string& name() const noexcept { return name_; }
  /// The file's size, bytes.
  std::uint64_t size() const noexcept { return source_.size(); }
  /// Where the reader reads (for tools that copy or scan beyond the valid data).
  ReplaySource& source() noexcept { return source_; }

  /// Decodes the next valid chunk into `out` (reusing its storage) and its place into `info`.
  /// false at the end of the valid data; then tail() is final. Never throws for bad data.
  bool next(DecodedChunk& out, ReplayChunkInfo* info = nullptr);
  /// next() without decoding: checks the next chunk's header, its place in the sequence and that
  /// its payload is in the file, without reading the payload (neither its checksum nor its
  /// contents), so that the tail is reached in a few reads per chunk. Only the last chunk's payload
  /// is decoded, when the footer comes, for the final state hash the footer must match. The tail
  /// is checked as next() checks it.
  bool skip(ReplayChunkInfo* info = nullptr);

  const ReplayTail& tail() const noexcept { return tail_; }
  /// Version 2: the run summary of the summary record before the footer; set only when that
  /// record and the footer after it check out (valid once at_end()).
  const std::optional<RunSummary>& summary() const noexcept { return summary_; }
  /// Whether the valid data has ended (next() returned false).
  bool at_end() const noexcept { return ended_; }
  /// The file ends with a footer that matches the chunks, and nothing after it.
  bool complete() const noexcept { return ended_ && tail_.has_footer && tail_.problem.empty(); }
  /// One line for a file that is not complete (after the end): "NAME: truncated at offset X
  /// (chunk K): problem" when the file ends too soon, "NAME: corrupt at offset X (chunk K):
  /// problem" when its bytes there do not check out (a checksum, a sequence, a payload that does
  /// not decode, a footer that does not match), or "NAME: no footer after chunk K (offset X): the
  /// recording was cut off". "" for a complete file.
  std::string tail_message() const;

 private:
  void stop(std::uint64_t at, Problem problem);
  bool advance(DecodedChunk* out, ReplayChunkInfo* info);
  bool read_chunk(std::uint64_t at, std::string_view head, DecodedChunk* out, ReplayChunkInfo* info);
  bool settle_last_hash();
  bool read_footer(std::uint64_t at, std::string_view head);
  bool read_summary(std::uint64_t at, std::string_view head);

  ReplaySource source_;
  std::string name_;
  ReplayHeader header_;
  std::uint64_t header_end_ = 0;
  std::uint64_t pos_ = 0;
  bool ended_ = false;
  ReplayTail tail_;
  // A summary record read and waiting for the footer that must follow it.
  std::optional<RunSummary> pending_summary_;
  std::uint64_t summary_size_ = 0;
  std::optional<RunSummary> summary_;
  // The last chunk when skip() passed it: its offset and header, for its final hash.
  std::optional<std::pair<std::uint64_t, ReplayChunkHeader>> skipped_last_;
};

/// A whole file in memory: for tests, tools and small files.
struct ReplayContents {
  ReplayHeader header;
  std::vector<TickInput> inputs;
  std::vector<Keyframe> keyframes;
  std::vector<ReplayChunkInfo> chunks;
  ReplayTail tail;
  bool complete = false;
  std::string tail_message;
  /// Version 2: the summary record's contents (a complete file closed with a summary).
  std::optional<RunSummary> summary;
};

/// Reads every valid chunk. Throws InputError for a bad header (as ReplayReader).
ReplayContents read_replay(std::string_view bytes, const std::string& name);
/// The same from `source` (a file read one chunk at a time: memory for the contents only).
ReplayContents read_replay(ReplaySource source, const std::string& name);

/// Checks the fixed header and parses the configuration at the start of `bytes` (at least the
/// header and the configuration; more is ignored) into `out`; returns the offset of the first
/// chunk. Throws InputError "NAME: offset N: problem" (what ReplayReader's constructor does).
std::uint64_t read_replay_header(std::string_view bytes, const std::string& name, ReplayHeader& out);
/// The same, reading only the fixed header and the configuration from `source`.
std::uint64_t read_replay_header(ReplaySource& source, const std::string& name, ReplayHeader& out);

/// What a recording says about itself, from its header and its tail, its chunks not decoded.
struct RecordingMeta {
  ReplayHeader header;
  bool has_footer = false;  ///< the file ends with a footer that matches its chunks (complete)
  ReplayFooter footer{};
  std::optional<RunSummary> summary;  ///< v2 files closed with a summary that checks out
  std::uint64_t file_size = 0;
  /// Why the data ends before the end of the file ("" when it ends with its footer, or when it
  /// simply has no footer: a cut-off run), as ReplayTail::problem: a chunk header out of range or
  /// sequence, a footer or summary record that does not check out or does not match the chunks
  /// or the configuration, a second summary, bytes after the footer. has_footer is then false.
  std::string tail_problem;
  std::uint64_t tail_problem_offset = 0;
  /// ReplayReader::tail_message(): "" for a complete file, else the one line `info` prints.
  std::string tail_message;
};

/// Bounded memory, without decoding the chunks: opens the file (refusing at once one that is not
/// a regular file, as ReplaySource::open), reads the fixed header and the configuration, then
/// walks the chunk headers (ReplayReader::skip) to the summary record and the footer, and checks
/// them as `info` and `replay` do: the footer's chunk and tick counts and final hash against the
/// chunks (the last chunk is decoded for its hash), the summary record against the footer and the
/// configuration (run_summary_error), one summary at most. The payloads of the other chunks are
/// not read: to know that they are intact, read them (ReplayReader) or re-simulate them
/// (replay_session, the `--verify` paths). Throws InputError "FILE: offset N: problem" for a bad
/// header, like ReplayReader, or "FILE: cannot open …".
RecordingMeta read_recording_meta(const std::string& path);
/// read_recording_meta of a file already in memory (tests, the fuzzer).
RecordingMeta read_recording_meta(std::string_view bytes, const std::string& name);

}  // namespace sh
