// A structure-aware libFuzzer mutator for recordings (replays/FORMAT.md). Plain byte mutations
// almost never get past the CRCs at the door, so this one splits a recording into its sections
// (header and configuration, chunks, summary record, footer), mutates what is inside one of them —
// the configuration JSON, a chunk's decompressed payload, a chunk header's counts, the summary
// JSON, the footer's counts, or the order of the chunks — and seals it again: lengths, the zstd
// frame and every CRC recomputed. One mutation in eight stays a plain one, so that the checks at
// the door are still fuzzed. STEADYHAND_FUZZ_PLAIN=1 turns the mutator off (to compare coverage).
#include "steadyhand/replays/crc32c.hpp"

#include <zstd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

constexpr std::size_t kFileHeader = 36;
constexpr std::size_t kRecordHeader = 40;

std::uint32_t get32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}
void put32(std::string& s, std::size_t at, std::uint32_t v) { std::memcpy(s.data() + at, &v, 4); }
std::uint64_t get64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  std::memcpy(&v, s.data() + at, 8);
  return v;
}
void put64(std::string& s, std::size_t at, std::uint64_t v) { std::memcpy(s.data() + at, &v, 8); }
std::uint32_t crc(const std::string& s, std::size_t from, std::size_t n) {
  return sh::crc32c(std::string_view(s).substr(from, n));
}

// A small generator of our own (the mutator's choices follow libFuzzer's seed).
struct Pick {
  std::uint64_t s;
  std::uint32_t below(std::uint32_t n) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>((s >> 33) % n);
  }
};

// One section: its fixed header and its body (JSON, or a chunk's zstd frame).
struct Section {
  char kind;  // 'H' file header, 'C' chunk, 'S' summary, 'F' footer, 'T' trailing bytes
  std::string head;
  std::string body;
};

// The recording's sections, or nothing when the bytes are not laid out as one.
std::optional<std::vector<Section>> split(const std::string& b) {
  if (b.size() < kFileHeader || b.compare(0, 8, "SHREPLAY") != 0) return std::nullopt;
  const std::uint32_t config = get32(b, 12);
  if (config > b.size() - kFileHeader) return std::nullopt;
  std::vector<Section> out{{'H', b.substr(0, kFileHeader), b.substr(kFileHeader, config)}};
  std::size_t at = kFileHeader + config;
  while (at < b.size()) {
    const std::size_t left = b.size() - at;
    const std::string magic = left >= 4 ? b.substr(at, 4) : "";
    std::size_t body = 0;
    char kind = 'T';
    if (left >= kRecordHeader && magic == "SHRC") kind = 'C', body = get32(b, at + 24);
    if (left >= kRecordHeader && magic == "SHRS") kind = 'S', body = get32(b, at + 4);
    if (left >= kRecordHeader && magic == "SHRF") kind = 'F';
    if (kind == 'T' || body > left - kRecordHeader) {
      out.push_back({'T', b.substr(at), ""});
      break;
    }
    out.push_back({kind, b.substr(at, kRecordHeader), b.substr(at + kRecordHeader, body)});
    at += kRecordHeader + body;
  }
  return out;
}

// libFuzzer's own mutation of `s`, allowed to grow it by up to a quarter (and 64 bytes).
void mutate(std::string& s) {
  const std::size_t n = s.size();
  const std::size_t max = n + n / 4 + 64;
  s.resize(max);
  s.resize(LLVMFuzzerMutate(reinterpret_cast<std::uint8_t*>(s.data()), n, max));
}

// A chunk's payload, decompressed, mutated and compressed again; false when it was no zstd frame.
bool mutate_chunk_payload(Section& c) {
  const unsigned long long raw = ZSTD_getFrameContentSize(c.body.data(), c.body.size());
  if (raw == ZSTD_CONTENTSIZE_ERROR || raw == ZSTD_CONTENTSIZE_UNKNOWN || raw > (1u << 20)) return false;
  std::string payload(static_cast<std::size_t>(raw), '\0');
  const std::size_t got = ZSTD_decompress(payload.data(), payload.size(), c.body.data(), c.body.size());
  if (ZSTD_isError(got) || got != raw) return false;
  mutate(payload);
  std::string frame(ZSTD_compressBound(payload.size()), '\0');
  const std::size_t n = ZSTD_compress(frame.data(), frame.size(), payload.data(), payload.size(), 1);
  if (ZSTD_isError(n)) return false;
  frame.resize(n);
  c.body = frame;
  put32(c.head, 20, static_cast<std::uint32_t>(payload.size()));
  return true;
}

// A chunk header's counts (ticks, keyframes, first tick, index) nudged.
void nudge_chunk_header(Section& c, Pick& p) {
  const int d = static_cast<int>(p.below(5)) - 2;
  switch (p.below(4)) {
    case 0:
      put32(c.head, 16, get32(c.head, 16) + static_cast<std::uint32_t>(d));
      break;
    case 1: {
      std::uint16_t k = 0;
      std::memcpy(&k, c.head.data() + 28, 2);
      k = static_cast<std::uint16_t>(k + d);
      std::memcpy(c.head.data() + 28, &k, 2);
      break;
    }
    case 2:
      put64(c.head, 8, get64(c.head, 8) + static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
      break;
    default:
      put32(c.head, 4, get32(c.head, 4) + static_cast<std::uint32_t>(d));
      break;
  }
}

// Lengths and CRCs of every section from its contents; the footer's summary size follows the
// summary record before it.
void seal(std::vector<Section>& v) {
  std::size_t last_summary = 0;
  for (Section& s : v) {
    if (s.kind == 'H') {
      put32(s.head, 12, static_cast<std::uint32_t>(s.body.size()));
      put32(s.head, 28, crc(s.body, 0, s.body.size()));
      put32(s.head, 32, crc(s.head, 0, 32));
    } else if (s.kind == 'C') {
      put32(s.head, 24, static_cast<std::uint32_t>(s.body.size()));
      put32(s.head, 32, crc(s.body, 0, s.body.size()));
      put32(s.head, 36, crc(s.head, 0, 36));
    } else if (s.kind == 'S') {
      put32(s.head, 4, static_cast<std::uint32_t>(s.body.size()));
      put32(s.head, 8, crc(s.body, 0, s.body.size()));
      put32(s.head, 36, crc(s.head, 0, 36));
      last_summary = kRecordHeader + s.body.size();
    } else if (s.kind == 'F') {
      if (get64(s.head, 24) != 0) put64(s.head, 24, last_summary);
      put32(s.head, 36, crc(s.head, 0, 36));
    }
  }
}

// One structured mutation of the sections (false: none applied).
bool mutate_sections(std::vector<Section>& v, Pick& p) {
  std::vector<std::size_t> chunks;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].kind == 'C') chunks.push_back(i);
  const auto any = [&](char kind) -> Section* {
    for (Section& s : v)
      if (s.kind == kind) return &s;
    return nullptr;
  };
  switch (p.below(7)) {
    case 0:
      mutate(v[0].body);
      return true;  // the configuration JSON
    case 1:
    case 2:
      return !chunks.empty() && mutate_chunk_payload(v[chunks[p.below(static_cast<std::uint32_t>(chunks.size()))]]);
    case 3:
      if (chunks.empty()) return false;
      nudge_chunk_header(v[chunks[p.below(static_cast<std::uint32_t>(chunks.size()))]], p);
      return true;
    case 4: {
      Section* summary = any('S');
      if (summary) mutate(summary->body);
      return summary != nullptr;
    }
    case 5: {
      // The footer's tick count (offset 8) or final hash (offset 16), one more than it says.
      Section* footer = any('F');
      const std::size_t at = 8 * (p.below(2) + 1);
      if (footer) put64(footer->head, at, get64(footer->head, at) + 1);
      return footer != nullptr;
    }
    default:
      // Drop or repeat a chunk: the index and first-tick sequence checks.
      if (chunks.empty()) return false;
      const std::size_t i = chunks[p.below(static_cast<std::uint32_t>(chunks.size()))];
      if (p.below(2) == 0)
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
      else
        v.insert(v.begin() + static_cast<std::ptrdiff_t>(i), v[i]);
      return true;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  static const bool plain = std::getenv("STEADYHAND_FUZZ_PLAIN") != nullptr;
  Pick p{seed};
  if (plain || p.below(8) == 0) return LLVMFuzzerMutate(data, size, max_size);
  std::optional<std::vector<Section>> v = split(std::string(reinterpret_cast<const char*>(data), size));
  if (!v || !mutate_sections(*v, p)) return LLVMFuzzerMutate(data, size, max_size);
  seal(*v);
  std::string out;
  for (const Section& s : *v) out += s.head + s.body;
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}
