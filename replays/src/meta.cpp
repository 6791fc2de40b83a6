// read_recording_meta: a recording's header and tail without its chunks, in bounded memory.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstring>

namespace sh {

namespace {

// Reads the footer at the end and the summary record its summary_size points at.
class TailReader {
 public:
  TailReader(RecordingMeta& m, ReplaySource& source, std::uint64_t header_end)
      : m_(m), source_(source), header_end_(header_end) {}

  void run() {
    const std::uint64_t size = m_.file_size;
    if (size < header_end_ + kReplayRecordHeaderSize) return;
    const std::uint64_t at = size - kReplayRecordHeaderSize;
    const std::string_view f = source_.read(at, kReplayRecordHeaderSize);
    // Not a footer: the run was cut off (or the tail is damaged; the forward reader says which).
    if (f.size() < kReplayRecordHeaderSize || std::memcmp(f.data(), kFooterMagic, 4) != 0) return;
    if (MaybeProblem e = decode_footer(f, m_.footer)) return fail(at, e->message);
    if (m_.header.format_version < 2 && m_.footer.summary_size != 0)
      return fail(at, "footer reserved fields are not zero");
    m_.has_footer = true;
    if (m_.footer.summary_size != 0) read_summary(at);
  }

 private:
  void fail(std::uint64_t at, std::string problem) {
    m_.tail_problem = std::move(problem);
    m_.tail_problem_offset = at;
  }

  void read_summary(std::uint64_t footer_at) {
    const std::uint64_t size = m_.footer.summary_size;
    if (size > footer_at - header_end_)
      return fail(footer_at, "the footer's summary size " + std::to_string(size) + " reaches into the header");
    const std::uint64_t at = footer_at - size;
    const std::string_view rec = source_.read(at, static_cast<std::size_t>(size));
    ReplaySummaryHeader h{};
    if (MaybeProblem e = decode_summary_header(rec, h)) return fail(at, e->message);
    if (kReplayRecordHeaderSize + std::uint64_t{h.json_length} != size)
      return fail(at, "the summary record's length does not match the footer's summary size");
    if (h.chunk_count != m_.footer.chunk_count || h.tick_count != m_.footer.tick_count)
      return fail(at, "the summary record does not match the footer");
    const std::string_view json = rec.substr(kReplayRecordHeaderSize);
    if (crc32c(json) != h.json_crc) return fail(at + kReplayRecordHeaderSize, "summary checksum mismatch");
    RunSummary s;
    if (MaybeProblem e = parse_run_summary_json(json, s)) return fail(at + kReplayRecordHeaderSize, e->message);
    m_.summary = std::move(s);
  }

  RecordingMeta& m_;
  ReplaySource& source_;
  std::uint64_t header_end_;
};

RecordingMeta read_meta(ReplaySource& source, const std::string& name) {
  RecordingMeta m;
  m.file_size = source.size();
  const std::uint64_t header_end = read_replay_header(source, name, m.header);
  TailReader(m, source, header_end).run();
  return m;
}

}  // namespace

RecordingMeta read_recording_meta(std::string_view bytes, const std::string& name) {
  ReplaySource source = ReplaySource::memory(bytes);
  return read_meta(source, name);
}

RecordingMeta read_recording_meta(const std::string& path) {
  ReplaySource source = ReplaySource::open(path);
  return read_meta(source, path);
}

}  // namespace sh
