#include "steadyhand/replays/format.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/replays/crc32c.hpp"

#include "pose_codec.hpp"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace sh {

// The in-memory structs mirror the on-disk layout exactly (no padding), which pins the layout
// documented in replays/FORMAT.md. Serialisation is still field by field, little-endian.
static_assert(sizeof(ReplayFileHeader) == kReplayFileHeaderSize);
static_assert(offsetof(ReplayFileHeader, format_version) == 8);
static_assert(offsetof(ReplayFileHeader, fixed_size) == 10);
static_assert(offsetof(ReplayFileHeader, config_length) == 12);
static_assert(offsetof(ReplayFileHeader, program_version) == 16);
static_assert(offsetof(ReplayFileHeader, config_crc) == 28);
static_assert(offsetof(ReplayFileHeader, header_crc) == 32);
static_assert(sizeof(ReplayChunkHeader) == kReplayRecordHeaderSize);
static_assert(offsetof(ReplayChunkHeader, chunk_index) == 4);
static_assert(offsetof(ReplayChunkHeader, first_tick) == 8);
static_assert(offsetof(ReplayChunkHeader, tick_count) == 16);
static_assert(offsetof(ReplayChunkHeader, raw_length) == 20);
static_assert(offsetof(ReplayChunkHeader, compressed_length) == 24);
static_assert(offsetof(ReplayChunkHeader, keyframe_count) == 28);
static_assert(offsetof(ReplayChunkHeader, payload_crc) == 32);
static_assert(offsetof(ReplayChunkHeader, header_crc) == 36);
static_assert(sizeof(ReplayFooter) == kReplayRecordHeaderSize);
static_assert(offsetof(ReplayFooter, tick_count) == 8);
static_assert(offsetof(ReplayFooter, final_hash) == 16);
static_assert(offsetof(ReplayFooter, summary_size) == 24);
static_assert(offsetof(ReplayFooter, reserved1) == 32);
static_assert(offsetof(ReplayFooter, crc) == 36);
static_assert(sizeof(ReplaySummaryHeader) == kReplayRecordHeaderSize);
static_assert(offsetof(ReplaySummaryHeader, json_length) == 4);
static_assert(offsetof(ReplaySummaryHeader, json_crc) == 8);
static_assert(offsetof(ReplaySummaryHeader, chunk_count) == 12);
static_assert(offsetof(ReplaySummaryHeader, tick_count) == 16);
static_assert(offsetof(ReplaySummaryHeader, reserved0) == 24);
static_assert(offsetof(ReplaySummaryHeader, reserved1) == 32);
static_assert(offsetof(ReplaySummaryHeader, header_crc) == 36);
static_assert(kReplayMaxCompressedChunkBytes >= ZSTD_COMPRESSBOUND(kReplayMaxRawChunkBytes));

namespace {

using pose_codec::Cursor;
using pose_codec::PoseBits;

void put_u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void put_u16(std::string& s, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffU));
}
void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffU));
}
void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xffU));
}
void put_f64(std::string& s, double v) { put_u64(s, std::bit_cast<std::uint64_t>(v)); }
void put_varint(std::string& s, std::uint64_t v) {
  while (v >= 0x80) {
    s.push_back(static_cast<char>((v & 0x7fU) | 0x80U));
    v >>= 7;
  }
  s.push_back(static_cast<char>(v));
}

std::uint64_t get_le(const char* p, int n) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}
std::uint16_t get_u16(const char* p) noexcept { return static_cast<std::uint16_t>(get_le(p, 2)); }
std::uint32_t get_u32(const char* p) noexcept { return static_cast<std::uint32_t>(get_le(p, 4)); }
std::uint64_t get_u64(const char* p) noexcept { return get_le(p, 8); }

// The pose of a tick as 7 bit patterns (x, y, z, qw, qx, qy, qz).
void pose_bits(const Pose& p, std::uint64_t out[7]) noexcept {
  const double v[7] = {p.p.x(), p.p.y(), p.p.z(), p.q.w(), p.q.x(), p.q.y(), p.q.z()};
  for (int i = 0; i < 7; ++i) out[i] = std::bit_cast<std::uint64_t>(v[i]);
}

constexpr std::uint8_t kFlagFault = 1;  // the pose was not finite: stored as zeros

bool pose_finite(const Pose& p) noexcept {
  return std::isfinite(p.p.x()) && std::isfinite(p.p.y()) && std::isfinite(p.p.z()) && std::isfinite(p.q.w()) &&
         std::isfinite(p.q.x()) && std::isfinite(p.q.y()) && std::isfinite(p.q.z());
}

// A decoder's problem, at the start of what it was given.
Problem problem(std::string message) { return {std::move(message), std::nullopt}; }

std::string finish_record_header(std::string s) {
  put_u32(s, crc32c(s));
  return s;
}

}  // namespace

std::string encode_file_header(std::string_view program_version, std::uint32_t config_length, std::uint32_t config_crc,
                               std::uint16_t format_version) {
  std::string s(kReplayMagic, sizeof kReplayMagic);
  put_u16(s, format_version);
  put_u16(s, static_cast<std::uint16_t>(kReplayFileHeaderSize));
  put_u32(s, config_length);
  char v[12] = {};
  std::memcpy(v, program_version.data(), std::min<std::size_t>(program_version.size(), sizeof v));
  s.append(v, sizeof v);
  put_u32(s, config_crc);
  return finish_record_header(std::move(s));
}

MaybeProblem decode_file_header(std::string_view b, ReplayFileHeader& h) {
  if (b.size() < kReplayFileHeaderSize)
    return problem("file too short for the " + std::to_string(kReplayFileHeaderSize) + "-byte header (" +
                   std::to_string(b.size()) + " bytes)");
  if (std::memcmp(b.data(), kReplayMagic, sizeof kReplayMagic) != 0)
    return problem("not a steadyhand replay (wrong magic bytes)");
  std::memcpy(h.magic, b.data(), 8);
  h.format_version = get_u16(b.data() + 8);
  h.fixed_size = get_u16(b.data() + 10);
  h.config_length = get_u32(b.data() + 12);
  std::memcpy(h.program_version, b.data() + 16, 12);
  h.config_crc = get_u32(b.data() + 28);
  h.header_crc = get_u32(b.data() + 32);
  if (h.header_crc != crc32c(b.substr(0, 32))) return problem("header checksum mismatch");
  if (h.format_version < kReplayOldestFormatVersion || h.format_version > kReplayFormatVersion)
    return problem("format version " + std::to_string(h.format_version) +
                   " is not supported (this program reads versions " + std::to_string(kReplayOldestFormatVersion) +
                   " to " + std::to_string(kReplayFormatVersion) + ")");
  if (h.fixed_size != kReplayFileHeaderSize)
    return problem("header size " + std::to_string(h.fixed_size) + " is not 36");
  if (h.config_length == 0 || h.config_length > kReplayMaxConfigBytes)
    return problem("configuration length " + std::to_string(h.config_length) + " is out of range (1.." +
                   std::to_string(kReplayMaxConfigBytes) + ")");
  return std::nullopt;
}

std::string encode_chunk(std::uint32_t chunk_index, std::span<const TickRecord> records,
                         std::uint32_t keyframe_interval, int zstd_level, std::uint16_t format_version) {
  return encode_chunk(chunk_index, records, keyframe_interval, zstd_level, format_version, chosen_simd_build());
}

std::string encode_chunk(std::uint32_t chunk_index, std::span<const TickRecord> records,
                         std::uint32_t keyframe_interval, int zstd_level, std::uint16_t format_version,
                         SimdBuild build) {
  // The writer's preconditions: what reaches here was checked at the edge (RecordingOptions).
  SH_DEMAND(has_simd_build(build), std::string("this CPU has no ") + simd_build_name(build) + " build");
  SH_DEMAND(!records.empty() && records.size() <= kReplayMaxTicksPerChunk,
            "1.." + std::to_string(kReplayMaxTicksPerChunk) + " records per chunk");
  SH_DEMAND(keyframe_interval != 0, "keyframe interval must be >= 1");
  const std::uint64_t first = records.front().tick;
  for (std::size_t i = 0; i < records.size(); ++i) SH_DEMAND(records[i].tick == first + i, "ticks are not consecutive");

  // Columns, one field of every tick after another, so that zstd sees similar bytes together
  // (the pose columns as described in pose_codec.hpp).
  std::string raw;
  raw.reserve(records.size() * 40 + 256);
  const std::size_t n = records.size();
  std::vector<std::uint8_t> flags(n);
  std::vector<PoseBits> bits(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (pose_finite(records[i].input.pose)) {
      pose_bits(records[i].input.pose, bits[i].data());
    } else {
      flags[i] = kFlagFault;
      bits[i].fill(0);
    }
  }
  if (format_version >= 3)
    pose_codec::encode_v3(bits, raw, format_version >= 4, build);
  else
    pose_codec::encode_v2(bits, raw);
  for (std::size_t i = 0; i < n; ++i) put_u8(raw, flags[i]);
  std::uint32_t prev_buttons = 0;
  for (const TickRecord& r : records) {
    put_varint(raw, r.input.buttons ^ prev_buttons);
    prev_buttons = r.input.buttons;
  }
  for (const TickRecord& r : records) put_u8(raw, static_cast<std::uint8_t>(r.input.command.kind));
  for (const TickRecord& r : records)
    if (r.input.command.kind == CommandKind::SetMethod) put_u8(raw, static_cast<std::uint8_t>(r.input.command.method));
  std::uint16_t keyframes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TickRecord& r = records[i];
    if (!is_keyframe_tick(r.tick, keyframe_interval) && i + 1 != n) continue;
    ++keyframes;
    put_varint(raw, i);
    put_u64(raw, r.state_hash);
    // Version 3: the tool position relative to the tick's input position (the same for a tool pose).
    for (int k = 0; k < 3; ++k) {
      const auto u = std::bit_cast<std::uint64_t>(r.tool_p[k]);
      put_u64(raw, format_version >= 3 ? pose_codec::relative_bits(u, bits[i][static_cast<std::size_t>(k)]) : u);
    }
    for (const Vec3* v : {&r.wrench.force, &r.wrench.torque})
      for (int k = 0; k < 3; ++k) put_f64(raw, (*v)[k]);
    put_f64(raw, r.separation_mm);
    put_u8(raw, static_cast<std::uint8_t>(r.phase));
  }
  SH_DEMAND(raw.size() <= kReplayMaxRawChunkBytes, "payload too large");

  std::string payload(ZSTD_compressBound(raw.size()), '\0');
  const std::size_t z = ZSTD_compress(payload.data(), payload.size(), raw.data(), raw.size(), zstd_level);
  SH_DEMAND(!ZSTD_isError(z), std::string("zstd: ") + ZSTD_getErrorName(z));
  payload.resize(z);

  std::string s(kChunkMagic, sizeof kChunkMagic);
  put_u32(s, chunk_index);
  put_u64(s, first);
  put_u32(s, static_cast<std::uint32_t>(n));
  put_u32(s, static_cast<std::uint32_t>(raw.size()));
  put_u32(s, static_cast<std::uint32_t>(payload.size()));
  put_u16(s, keyframes);
  put_u16(s, 0);
  put_u32(s, crc32c(payload));
  s = finish_record_header(std::move(s));
  s += payload;
  return s;
}

std::string encode_footer(std::uint32_t chunk_count, std::uint64_t tick_count, std::uint64_t final_hash,
                          std::uint64_t summary_size) {
  std::string s(kFooterMagic, sizeof kFooterMagic);
  put_u32(s, chunk_count);
  put_u64(s, tick_count);
  put_u64(s, final_hash);
  put_u64(s, summary_size);
  put_u32(s, 0);
  return finish_record_header(std::move(s));
}

std::string encode_summary_record(std::uint32_t chunk_count, std::uint64_t tick_count, std::string_view json) {
  SH_DEMAND(!json.empty() && json.size() <= kReplayMaxSummaryBytes,
            "the summary JSON must be 1.." + std::to_string(kReplayMaxSummaryBytes) + " bytes");
  std::string s(kSummaryMagic, sizeof kSummaryMagic);
  put_u32(s, static_cast<std::uint32_t>(json.size()));
  put_u32(s, crc32c(json));
  put_u32(s, chunk_count);
  put_u64(s, tick_count);
  put_u64(s, 0);
  put_u32(s, 0);
  s = finish_record_header(std::move(s));
  s += json;
  return s;
}

MaybeProblem decode_summary_header(std::string_view b, ReplaySummaryHeader& h) {
  if (b.size() < kReplayRecordHeaderSize) return problem("incomplete summary record header");
  if (std::memcmp(b.data(), kSummaryMagic, 4) != 0) return problem("not a summary record (wrong magic bytes)");
  if (get_u32(b.data() + 36) != crc32c(b.substr(0, 36))) return problem("summary record header checksum mismatch");
  std::memcpy(h.magic, b.data(), 4);
  h.json_length = get_u32(b.data() + 4);
  h.json_crc = get_u32(b.data() + 8);
  h.chunk_count = get_u32(b.data() + 12);
  h.tick_count = get_u64(b.data() + 16);
  h.reserved0 = get_u64(b.data() + 24);
  h.reserved1 = get_u32(b.data() + 32);
  h.header_crc = get_u32(b.data() + 36);
  if (h.json_length == 0 || h.json_length > kReplayMaxSummaryBytes)
    return problem("summary length " + std::to_string(h.json_length) + " is out of range (1.." +
                   std::to_string(kReplayMaxSummaryBytes) + ")");
  if (h.reserved0 != 0 || h.reserved1 != 0) return problem("summary record reserved fields are not zero");
  return std::nullopt;
}

MaybeProblem decode_chunk_header(std::string_view b, ReplayChunkHeader& h) {
  if (b.size() < kReplayRecordHeaderSize) return problem("incomplete chunk header");
  if (std::memcmp(b.data(), kChunkMagic, 4) != 0) return problem("not a chunk (wrong magic bytes)");
  if (get_u32(b.data() + 36) != crc32c(b.substr(0, 36))) return problem("chunk header checksum mismatch");
  std::memcpy(h.magic, b.data(), 4);
  h.chunk_index = get_u32(b.data() + 4);
  h.first_tick = get_u64(b.data() + 8);
  h.tick_count = get_u32(b.data() + 16);
  h.raw_length = get_u32(b.data() + 20);
  h.compressed_length = get_u32(b.data() + 24);
  h.keyframe_count = get_u16(b.data() + 28);
  h.reserved = get_u16(b.data() + 30);
  h.payload_crc = get_u32(b.data() + 32);
  h.header_crc = get_u32(b.data() + 36);
  if (h.tick_count == 0 || h.tick_count > kReplayMaxTicksPerChunk)
    return problem("tick count " + std::to_string(h.tick_count) + " is out of range (1.." +
                   std::to_string(kReplayMaxTicksPerChunk) + ")");
  if (h.raw_length == 0 || h.raw_length > kReplayMaxRawChunkBytes)
    return problem("payload length " + std::to_string(h.raw_length) + " is out of range");
  if (h.compressed_length == 0 || h.compressed_length > kReplayMaxCompressedChunkBytes)
    return problem("compressed length " + std::to_string(h.compressed_length) + " is out of range");
  if (h.keyframe_count == 0 || h.keyframe_count > h.tick_count)
    return problem("keyframe count " + std::to_string(h.keyframe_count) + " is out of range");
  if (h.reserved != 0) return problem("reserved field is not zero");
  return std::nullopt;
}

MaybeProblem decode_footer(std::string_view b, ReplayFooter& f) {
  if (b.size() < kReplayRecordHeaderSize) return problem("incomplete footer");
  if (std::memcmp(b.data(), kFooterMagic, 4) != 0) return problem("not a footer (wrong magic bytes)");
  if (get_u32(b.data() + 36) != crc32c(b.substr(0, 36))) return problem("footer checksum mismatch");
  std::memcpy(f.magic, b.data(), 4);
  f.chunk_count = get_u32(b.data() + 4);
  f.tick_count = get_u64(b.data() + 8);
  f.final_hash = get_u64(b.data() + 16);
  f.summary_size = get_u64(b.data() + 24);
  f.reserved1 = get_u32(b.data() + 32);
  f.crc = get_u32(b.data() + 36);
  if (f.reserved1 != 0) return problem("footer reserved fields are not zero");
  if (f.summary_size != 0 &&
      (f.summary_size <= kReplayRecordHeaderSize || f.summary_size > kReplayRecordHeaderSize + kReplayMaxSummaryBytes))
    return problem("footer: summary size " + std::to_string(f.summary_size) + " is out of range");
  return std::nullopt;
}

namespace {

// The payload decompressed into raw, checked against the header's lengths and checksum.
MaybeProblem inflate_payload(const ReplayChunkHeader& h, std::string_view payload, std::string& raw) {
  if (payload.size() != h.compressed_length) return problem("incomplete payload");
  if (crc32c(payload) != h.payload_crc) return problem("payload checksum mismatch");
  const unsigned long long content = ZSTD_getFrameContentSize(payload.data(), payload.size());
  if (content != h.raw_length) return problem("compressed frame does not hold the stated payload length");
  raw.resize(h.raw_length);
  const std::size_t z = ZSTD_decompress(raw.data(), raw.size(), payload.data(), payload.size());
  if (ZSTD_isError(z)) return problem(std::string("zstd: ") + ZSTD_getErrorName(z));
  if (z != h.raw_length) return problem("decompressed payload length differs from the header");
  return std::nullopt;
}

// The ticks' flags, and their poses from the pose columns' bits (NaNs for a fault).
MaybeProblem read_poses(const ReplayChunkHeader& h, const std::vector<PoseBits>& bits, Cursor& c, DecodedChunk& out) {
  const std::size_t n = h.tick_count;
  out.inputs.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t flag = c.u8();
    TickInput& in = out.inputs[i];
    const auto d = [&](std::size_t f) { return std::bit_cast<double>(bits[i][f]); };
    if (flag == kFlagFault) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      in.pose.p = Vec3(nan, nan, nan);
      in.pose.q = Quat(nan, nan, nan, nan);
    } else if (flag == 0) {
      in.pose.p = Vec3(d(0), d(1), d(2));
      in.pose.q = Quat(d(3), d(4), d(5), d(6));
      if (!pose_finite(in.pose))
        return problem("tick " + std::to_string(h.first_tick + i) + ": the pose is not finite");
    } else {
      return problem("tick " + std::to_string(h.first_tick + i) + ": unknown flags " + std::to_string(flag));
    }
  }
  return std::nullopt;
}

// The ticks' buttons (each a change from the tick before), commands and the methods they set.
MaybeProblem read_buttons_and_commands(const ReplayChunkHeader& h, Cursor& c, DecodedChunk& out) {
  const std::size_t n = h.tick_count;
  std::uint32_t buttons = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t x = c.varint();
    if (x > 0xffffffffULL) return problem("tick " + std::to_string(h.first_tick + i) + ": buttons out of range");
    buttons ^= static_cast<std::uint32_t>(x);
    out.inputs[i].buttons = buttons;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t k = c.u8();
    if (k > static_cast<std::uint8_t>(CommandKind::SetMethod))
      return problem("tick " + std::to_string(h.first_tick + i) + ": unknown command " + std::to_string(k));
    out.inputs[i].command = Command{static_cast<CommandKind>(k), Method::DFC6};
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (out.inputs[i].command.kind != CommandKind::SetMethod) continue;
    const std::uint8_t m = c.u8();
    if (m > static_cast<std::uint8_t>(Method::DFC6C))
      return problem("tick " + std::to_string(h.first_tick + i) + ": unknown method " + std::to_string(m));
    out.inputs[i].command.method = static_cast<Method>(m);
  }
  if (!c.ok) return problem("payload ends inside the buttons or commands");
  return std::nullopt;
}

// The keyframes, in tick order, the last at the chunk's last tick (version 3: the tool position
// relative to the tick's input position).
MaybeProblem read_keyframes(const ReplayChunkHeader& h, const std::vector<PoseBits>& bits, Cursor& c,
                            std::uint16_t format_version, DecodedChunk& out) {
  const std::size_t n = h.tick_count;
  out.keyframes.resize(h.keyframe_count);
  std::uint64_t prev = 0;
  for (std::size_t k = 0; k < h.keyframe_count; ++k) {
    Keyframe& kf = out.keyframes[k];
    const std::uint64_t i = c.varint();
    if (!c.ok || i >= n || (k > 0 && i <= prev))
      return problem("keyframe " + std::to_string(k) + ": tick out of order or range");
    prev = i;
    kf.tick = h.first_tick + i;
    kf.state_hash = c.u64();
    double v[10];
    for (double& x : v) x = std::bit_cast<double>(c.u64());
    if (format_version >= 3)
      for (std::size_t a = 0; a < 3; ++a)
        v[a] = std::bit_cast<double>(pose_codec::absolute_bits(std::bit_cast<std::uint64_t>(v[a]), bits[i][a]));
    kf.tool_p = Vec3(v[0], v[1], v[2]);
    kf.force = Vec3(v[3], v[4], v[5]);
    kf.torque = Vec3(v[6], v[7], v[8]);
    kf.separation_mm = v[9];
    const std::uint8_t ph = c.u8();
    if (!c.ok) return problem("payload ends inside the keyframes");
    if (ph > static_cast<std::uint8_t>(Phase::TimedOut))
      return problem("keyframe " + std::to_string(k) + ": unknown phase");
    kf.phase = static_cast<Phase>(ph);
  }
  if (prev + 1 != n) return problem("the last tick has no keyframe");
  return std::nullopt;
}

}  // namespace

// The payload's parts in the order encode_chunk writes them: the pose columns, the flags, the
// buttons and commands, the keyframes, and nothing after.
MaybeProblem decode_chunk_payload(const ReplayChunkHeader& h, std::string_view payload, DecodedChunk& out,
                                  std::uint16_t format_version) {
  thread_local std::string raw;
  if (MaybeProblem p = inflate_payload(h, payload, raw)) return p;
  Cursor c{raw.data(), raw.data() + raw.size()};
  thread_local std::vector<PoseBits> bits;
  bits.resize(h.tick_count);
  if (!(format_version >= 3 ? pose_codec::decode_v3(c, bits, format_version >= 4) : pose_codec::decode_v2(c, bits)))
    return problem("payload ends inside the poses or names an unknown predictor");
  if (!c.ok) return problem("payload ends inside the poses");
  if (MaybeProblem p = read_poses(h, bits, c, out)) return p;
  if (MaybeProblem p = read_buttons_and_commands(h, c, out)) return p;
  if (MaybeProblem p = read_keyframes(h, bits, c, format_version, out)) return p;
  if (c.p != c.end) return problem(std::to_string(c.end - c.p) + " unexpected bytes at the end of the payload");
  return std::nullopt;
}

}  // namespace sh
