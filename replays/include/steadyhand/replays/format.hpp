#pragma once
/// The binary layout of a replay file (replays/FORMAT.md): a fixed file header, the session
/// configuration as checksummed JSON, then zstd-compressed, CRC32C-checked chunks of per-tick
/// inputs with keyframes, and an optional footer. Every integer is little-endian.
/// This file holds the byte layout and the encoding of one chunk; replay_header.hpp holds the
/// configuration JSON, replay_reader.hpp / replay_writer.hpp read and write whole files.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/simd_build.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/engine/tick_record.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sh {

/// The 8 bytes every replay file starts with.
inline constexpr char kReplayMagic[8] = {'S', 'H', 'R', 'E', 'P', 'L', 'A', 'Y'};
/// The format version this program writes. It reads this one and every earlier one.
inline constexpr std::uint16_t kReplayFormatVersion = 4;
/// The oldest format version this program reads (version 1: no run information, no summary).
inline constexpr std::uint16_t kReplayOldestFormatVersion = 1;
/// Caps that keep a damaged or hostile file from making the reader allocate without bound.
/// The configuration JSON: the cap on the settings files it is made from (kMaxSettingsFileBytes).
inline constexpr auto kReplayMaxConfigBytes = static_cast<std::uint32_t>(kMaxSettingsFileBytes);
inline constexpr std::uint32_t kReplayMaxTicksPerChunk = 4096;      ///< ticks in one chunk
inline constexpr std::uint32_t kReplayMaxRawChunkBytes = 1U << 20;  ///< decompressed chunk payload
inline constexpr std::uint32_t kReplayMaxCompressedChunkBytes = (1U << 20) + (1U << 16);
inline constexpr std::uint32_t kReplayMaxSummaryBytes = 1U << 16;  ///< summary JSON (version 2)

/// The fixed file header (offset 0). Serialised field by field, little-endian, in this order with
/// no padding; the offsets are pinned by static_asserts in replay_format.cpp.
struct ReplayFileHeader {
  char magic[8];                 ///< kReplayMagic
  std::uint16_t format_version;  ///< kReplayOldestFormatVersion … kReplayFormatVersion
  std::uint16_t fixed_size;      ///< kReplayFileHeaderSize
  std::uint32_t config_length;   ///< bytes of configuration JSON after the fixed header
  char program_version[12];      ///< e.g. "0.1.0", NUL-padded
  std::uint32_t config_crc;      ///< CRC32C of the configuration JSON
  std::uint32_t header_crc;      ///< CRC32C of the 32 bytes before this field
};
inline constexpr std::size_t kReplayFileHeaderSize = 36;

/// Kinds of the 40-byte records that follow the configuration.
inline constexpr char kChunkMagic[4] = {'S', 'H', 'R', 'C'};
inline constexpr char kFooterMagic[4] = {'S', 'H', 'R', 'F'};
inline constexpr char kSummaryMagic[4] = {'S', 'H', 'R', 'S'};  ///< version 2: the run summary, before the footer
inline constexpr std::size_t kReplayRecordHeaderSize = 40;

/// The header of one chunk; the zstd frame of compressed_length bytes follows it.
struct ReplayChunkHeader {
  char magic[4];                    ///< kChunkMagic
  std::uint32_t chunk_index;        ///< 0, 1, 2, … in file order
  std::uint64_t first_tick;         ///< tick index of the chunk's first record (= ticks before it)
  std::uint32_t tick_count;         ///< 1 … kReplayMaxTicksPerChunk
  std::uint32_t raw_length;         ///< decompressed payload bytes, ≤ kReplayMaxRawChunkBytes
  std::uint32_t compressed_length;  ///< bytes of the zstd frame, ≤ kReplayMaxCompressedChunkBytes
  std::uint16_t keyframe_count;     ///< 1 … tick_count (the last tick always has one)
  std::uint16_t reserved;           ///< 0
  std::uint32_t payload_crc;        ///< CRC32C of the compressed payload
  std::uint32_t header_crc;         ///< CRC32C of the 36 bytes before this field
};

/// Version 2: the header of the run summary record, after the last chunk and right before the
/// footer; the summary JSON of json_length bytes follows it.
struct ReplaySummaryHeader {
  char magic[4];              ///< kSummaryMagic
  std::uint32_t json_length;  ///< 1 … kReplayMaxSummaryBytes
  std::uint32_t json_crc;     ///< CRC32C of the JSON
  std::uint32_t chunk_count;  ///< as in the footer: the chunks before the summary
  std::uint64_t tick_count;   ///< as in the footer
  std::uint64_t reserved0;    ///< 0
  std::uint32_t reserved1;    ///< 0
  std::uint32_t header_crc;   ///< CRC32C of the 36 bytes before this field
};

/// The optional footer, after the last chunk (and, version 2, after the summary record).
struct ReplayFooter {
  char magic[4];  ///< kFooterMagic
  std::uint32_t chunk_count;
  std::uint64_t tick_count;
  std::uint64_t final_hash;  ///< state hash after the last tick
  /// Version 2: bytes of the summary record (40-byte header + JSON) right before the footer, 0 =
  /// none, so that a reader finds the summary from the end of the file. Version 1: reserved, 0.
  std::uint64_t summary_size;
  std::uint32_t reserved1;  ///< 0
  std::uint32_t crc;        ///< CRC32C of the 36 bytes before this field
};

/// A checkpoint: the state hash after `tick` and a few readable parts of the state, so that a
/// diverging replay can say what differs.
struct Keyframe {
  std::uint64_t tick = 0;
  std::uint64_t state_hash = 0;
  Vec3 tool_p = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double separation_mm = 0.0;
  Phase phase = Phase::Waiting;
};

/// The fixed header bytes for a configuration JSON of the given length and CRC. `format_version`
/// other than kReplayFormatVersion is for tests (a version-1 file).
std::string encode_file_header(std::string_view program_version, std::uint32_t config_length, std::uint32_t config_crc,
                               std::uint16_t format_version = kReplayFormatVersion);
/// The same chunk, its columns' coding searched in `build` (the other takes chosen_simd_build(),
/// the widest this CPU has): every build gives the same bytes, which tests compare with Scalar's.
/// Only Avx512 has a search of its own; the others search as Scalar does. Throws ProgramError also
/// when the CPU lacks `build`.
std::string encode_chunk(std::uint32_t chunk_index, std::span<const TickRecord> records,
                         std::uint32_t keyframe_interval, int zstd_level, std::uint16_t format_version,
                         SimdBuild build);

/// Parses and checks the fixed header (magic, version 1 … kReplayFormatVersion, size, header CRC, config length cap).
/// Returns nullopt and fills `h` when valid, else the problem (without file name or offset).
MaybeProblem decode_file_header(std::string_view bytes, ReplayFileHeader& h);

/// One chunk (header + compressed payload) holding `records` (consecutive ticks starting at
/// records[0].tick), with a keyframe at every keyframe tick (is_keyframe_tick) and at the last
/// one. `zstd_level` as for ZSTD_compress. `format_version` other than
/// kReplayFormatVersion is for tests and benchmarks (version 1 and 2 share one chunk encoding).
/// Throws ProgramError when a precondition is broken (no records, too many, a gap, interval 0).
std::string encode_chunk(std::uint32_t chunk_index, std::span<const TickRecord> records,
                         std::uint32_t keyframe_interval, int zstd_level,
                         std::uint16_t format_version = kReplayFormatVersion);

/// The footer bytes (`summary_size` 0 = no summary record before it; always 0 in version 1).
std::string encode_footer(std::uint32_t chunk_count, std::uint64_t tick_count, std::uint64_t final_hash,
                          std::uint64_t summary_size = 0);

/// Version 2: the summary record (40-byte header + `json`) for a file of the given chunks and
/// ticks. Throws ProgramError when the JSON is empty or longer than kReplayMaxSummaryBytes.
std::string encode_summary_record(std::uint32_t chunk_count, std::uint64_t tick_count, std::string_view json);
/// Parses and checks a 40-byte summary record header (magic, CRC, length cap, reserved fields).
/// nullopt when valid, else the problem.
MaybeProblem decode_summary_header(std::string_view bytes, ReplaySummaryHeader& h);

/// Parses and checks a 40-byte chunk header. nullopt when valid, else the problem.
MaybeProblem decode_chunk_header(std::string_view bytes, ReplayChunkHeader& h);
/// Parses and checks a 40-byte footer. nullopt when valid, else the problem.
MaybeProblem decode_footer(std::string_view bytes, ReplayFooter& f);

/// A decoded chunk.
struct DecodedChunk {
  std::vector<TickInput> inputs;
  std::vector<Keyframe> keyframes;
};

/// Checks the payload CRC, decompresses and decodes `payload` (compressed_length bytes) of the
/// chunk with header `h` into `out` (reusing its storage). nullopt when valid, else the problem.
/// Rejects a non-finite pose, an unknown command or method, keyframes out of order.
/// `format_version` is the file's (the pose columns of version 3 differ from 1 and 2's).
MaybeProblem decode_chunk_payload(const ReplayChunkHeader& h, std::string_view payload, DecodedChunk& out,
                                  std::uint16_t format_version);

}  // namespace sh
