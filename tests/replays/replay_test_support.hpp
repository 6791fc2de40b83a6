#pragma once
// Shared helpers of the replay tests: deterministic tick records, temporary folders, and the
// decompressed payload of a chunk (and a chunk rebuilt around another one).
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/format.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <zstd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sh::test {

/// A deterministic record for tick k: a smooth pose with a seeded wobble, some buttons and
/// commands, and a fake state hash derived from k.
inline TickRecord synthetic_record(std::uint64_t k) {
  TickRecord r;
  r.tick = k;
  const double t = static_cast<double>(k) * 0.001;
  Rng rng(Rng::derive(42, k));
  r.input.pose.p = Vec3(10 * std::sin(t) + 1e-4 * rng.uniform(), 20 + t, -3 * std::cos(2 * t));
  r.input.pose.q = Quat(Eigen::AngleAxisd(0.3 * std::sin(t), Vec3(0.2, 0.5, 0.8).normalized()));
  r.input.buttons = (k / 700) % 3;
  if (k % 997 == 5) r.input.command = Command{CommandKind::SetMethod, static_cast<Method>(k % 5)};
  if (k % 1511 == 7) r.input.command = Command{CommandKind::Pause, Method::DFC6};
  r.state_hash = Rng::derive(7, k);
  r.tool_p = r.input.pose.p;
  r.wrench.force = Vec3(t, -t, 0.5);
  r.separation_mm = 1.0 + t;
  r.phase = k < 500 ? Phase::Waiting : Phase::Running;
  return r;
}

/// The problem's message, "" for none: what the decoders say, compared as text.
inline std::string message_of(const MaybeProblem& p) { return p ? p->message : std::string(); }

/// The decompressed payload of one chunk (its header and zstd frame, as encode_chunk writes it);
/// a frame that does not decompress to its stated size fails the test.
inline std::string chunk_raw_payload(std::string_view chunk) {
  const std::string_view z = chunk.substr(kReplayRecordHeaderSize);
  const unsigned long long size = ZSTD_getFrameContentSize(z.data(), z.size());
  EXPECT_TRUE(size != ZSTD_CONTENTSIZE_UNKNOWN && size != ZSTD_CONTENTSIZE_ERROR);
  if (size == ZSTD_CONTENTSIZE_UNKNOWN || size == ZSTD_CONTENTSIZE_ERROR) return {};
  std::string raw(size, '\0');
  EXPECT_EQ(ZSTD_decompress(raw.data(), raw.size(), z.data(), z.size()), raw.size());
  return raw;
}

/// The chunk with its payload replaced by `raw`, compressed, every length and checksum made right:
/// what a writer with a bug (or a forger) would write, which only the payload's decoding can refuse.
inline std::string chunk_with_raw_payload(std::string_view chunk, const std::string& raw) {
  std::string z(ZSTD_compressBound(raw.size()), '\0');
  z.resize(ZSTD_compress(z.data(), z.size(), raw.data(), raw.size(), 3));
  const auto put = [](std::string& s, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  std::string h(chunk.substr(0, 20));
  put(h, raw.size(), 4), put(h, z.size(), 4);
  h += chunk.substr(28, 4);
  put(h, crc32c(z), 4);
  put(h, crc32c(h), 4);
  return h + z;
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

inline bool same_input(const TickInput& a, const TickInput& b) {
  const double va[7] = {a.pose.p.x(), a.pose.p.y(), a.pose.p.z(), a.pose.q.w(),
                        a.pose.q.x(), a.pose.q.y(), a.pose.q.z()};
  const double vb[7] = {b.pose.p.x(), b.pose.p.y(), b.pose.p.z(), b.pose.q.w(),
                        b.pose.q.x(), b.pose.q.y(), b.pose.q.z()};
  for (int i = 0; i < 7; ++i)
    if (!same_bits(va[i], vb[i])) return false;
  return a.buttons == b.buttons && a.command.kind == b.command.kind &&
         (a.command.kind != CommandKind::SetMethod || a.command.method == b.command.method);
}

/// Encodes and decodes `recs` as one chunk of format `version` and expects every input back bit
/// for bit, and the last keyframe's tool position.
inline void expect_round_trip(const std::vector<TickRecord>& recs, std::uint16_t version) {
  const std::string bytes = encode_chunk(0, recs, 100, 3, version);
  ReplayChunkHeader h{};
  ASSERT_EQ(message_of(decode_chunk_header(bytes, h)), "");
  DecodedChunk d;
  ASSERT_EQ(message_of(decode_chunk_payload(h, std::string_view(bytes).substr(kReplayRecordHeaderSize), d, version)),
            "");
  ASSERT_EQ(d.inputs.size(), recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i)
    EXPECT_TRUE(same_input(d.inputs[i], recs[i].input)) << "tick " << recs[i].tick;
  EXPECT_EQ(d.keyframes.back().tool_p, recs.back().tool_p);
}

/// 300 records made by `make` (tick 0 to 299) with one odd value in the middle of two columns:
/// `v` at tick 150's position coordinate `p_axis` (0 = x) and `-v` at tick 151's quaternion
/// coefficient `q_axis` (Eigen's order: 0 = x, 1 = y, 2 = z, 3 = w).
template <class Make>
std::vector<TickRecord> records_with_odd_value(Make make, double v, int p_axis, int q_axis) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 300; ++k) recs.push_back(make(k));
  recs[150].input.pose.p(p_axis) = v;
  recs[151].input.pose.q.coeffs()(q_axis) = -v;
  return recs;
}

}  // namespace sh::test
