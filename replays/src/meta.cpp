// read_recording_meta: a recording's header and tail without its chunks, in bounded memory.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>

namespace sh {

namespace {

// Bytes [offset, offset + n) of the recording (fewer at its end).
using ReadAt = std::function<std::string(std::uint64_t offset, std::size_t n)>;

// Reads the footer at the end and the summary record its summary_size points at.
class TailReader {
 public:
  TailReader(RecordingMeta& m, const ReadAt& read, std::uint64_t header_end)
      : m_(m), read_(read), header_end_(header_end) {}

  void run() {
    const std::uint64_t size = m_.file_size;
    if (size < header_end_ + kReplayRecordHeaderSize) return;
    const std::uint64_t at = size - kReplayRecordHeaderSize;
    const std::string f = read_(at, kReplayRecordHeaderSize);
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
    const std::string rec = read_(at, static_cast<std::size_t>(size));
    ReplaySummaryHeader h{};
    if (MaybeProblem e = decode_summary_header(rec, h)) return fail(at, e->message);
    if (kReplayRecordHeaderSize + std::uint64_t{h.json_length} != size)
      return fail(at, "the summary record's length does not match the footer's summary size");
    if (h.chunk_count != m_.footer.chunk_count || h.tick_count != m_.footer.tick_count)
      return fail(at, "the summary record does not match the footer");
    const std::string_view json = std::string_view(rec).substr(kReplayRecordHeaderSize);
    if (crc32c(json) != h.json_crc) return fail(at + kReplayRecordHeaderSize, "summary checksum mismatch");
    RunSummary s;
    if (MaybeProblem e = parse_run_summary_json(json, s)) return fail(at + kReplayRecordHeaderSize, e->message);
    m_.summary = std::move(s);
  }

  RecordingMeta& m_;
  const ReadAt& read_;
  std::uint64_t header_end_;
};

RecordingMeta read_meta(const ReadAt& read, std::uint64_t file_size, const std::string& name) {
  RecordingMeta m;
  m.file_size = file_size;
  // The fixed header says how long the configuration is; read exactly that much more.
  std::string head = read(0, kReplayFileHeaderSize);
  ReplayFileHeader fh{};
  if (MaybeProblem e = decode_file_header(head, fh)) throw InputError(name, 0, *e);
  head = read(0, kReplayFileHeaderSize + std::size_t{fh.config_length});
  const std::uint64_t header_end = read_replay_header(head, name, m.header);
  TailReader(m, read, header_end).run();
  return m;
}

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};

}  // namespace

RecordingMeta read_recording_meta(std::string_view bytes, const std::string& name) {
  const ReadAt read = [bytes](std::uint64_t offset, std::size_t n) {
    return offset >= bytes.size() ? std::string() : std::string(bytes.substr(offset, n));
  };
  return read_meta(read, bytes.size(), name);
}

RecordingMeta read_recording_meta(const std::string& path) {
  const std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, std::string("cannot open the replay (") + std::strerror(errno) + ")");
  if (std::fseek(f.get(), 0, SEEK_END) != 0) throw InputError(path, "cannot seek in the replay");
  const long size = std::ftell(f.get());
  if (size < 0) throw InputError(path, "cannot seek in the replay");
  const ReadAt read = [&](std::uint64_t offset, std::size_t n) {
    std::string s(n, '\0');
    if (std::fseek(f.get(), static_cast<long>(offset), SEEK_SET) != 0)
      throw InputError(path, "cannot seek in the replay");
    s.resize(std::fread(s.data(), 1, n, f.get()));
    if (std::ferror(f.get()) != 0)
      throw InputError(path, std::string("cannot read the replay (") + std::strerror(errno) + ")");
    return s;
  };
  return read_meta(read, static_cast<std::uint64_t>(size), path);
}

}  // namespace sh
