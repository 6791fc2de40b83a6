// Format version 3: the pose columns are stored as float32 when every value of a chunk's column is
// one (a W5D's tool pose), else as doubles, each with the predictor that suits it; every value
// round-trips bit for bit either way; version 2 files still read; a damaged version-3 payload is a
// one-line error with its offset; and a float32 recording takes at most half of version 2's bytes.
#include "replay_test_support.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/reader.hpp"
#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

namespace sh {
namespace {

using test::message_of;

// v rounded to float32. Not inlined: GCC 12's vectoriser folds a pair of adjacent
// double → float → double round trips into no rounding at all.
[[gnu::noinline]] double to_float32(double v) { return static_cast<double>(static_cast<float>(v)); }

// The synthetic record of tick k with every pose coordinate rounded to float32, as a W5D delivers it.
TickRecord float32_record(std::uint64_t k) {
  TickRecord r = test::synthetic_record(k);
  Pose& p = r.input.pose;
  p.p = Vec3(to_float32(p.p.x()), to_float32(p.p.y()), to_float32(p.p.z()));
  p.q = Quat(to_float32(p.q.w()), to_float32(p.q.x()), to_float32(p.q.y()), to_float32(p.q.z()));
  r.tool_p = p.p;
  return r;
}

// A whole file (header, one chunk per 1000 records, footer) in format `version`.
std::string file_of(const std::vector<TickRecord>& recs, std::uint16_t version) {
  ReplayHeader h;
  h.config.pathway.name = "straight";
  h.config.pathway.points = {Vec3(0, 0, 0), Vec3(40, 0, 0), Vec3(80, 0, 0), Vec3(120, 0, 0)};
  h.device = "synthetic";
  h.program_version = "test";
  h.format_version = version;
  const std::string json = replay_header_json(h);
  std::string file = encode_file_header("test", static_cast<std::uint32_t>(json.size()), crc32c(json), version) + json;
  std::uint32_t index = 0;
  for (std::size_t at = 0; at < recs.size(); at += 1000) {
    const std::size_t n = std::min<std::size_t>(1000, recs.size() - at);
    file += encode_chunk(index++, std::span(recs).subspan(at, n), 100, 15, version);
  }
  return file + encode_footer(index, recs.size(), recs.back().state_hash);
}

// Encodes and decodes `recs` as one version-3 chunk and expects every input back bit for bit.
void expect_round_trip(const std::vector<TickRecord>& recs) { test::expect_round_trip(recs, 3); }

TEST(ReplayFormatV3, Float32ColumnsRoundTripBitForBitOddValuesIncluded) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 700; ++k) recs.push_back(float32_record(k));
  const double fmax = std::numeric_limits<float>::max(), fmin = std::numeric_limits<float>::denorm_min();
  recs[3].input.pose.p = Vec3(-0.0, fmin, -fmax);  // float extremes, a float subnormal
  recs[4].input.pose.q = Quat(-1, 0, 0, 0);        // a sign flip of w
  recs[5].input.pose.p = Vec3(std::ldexp(1.0, -130), to_float32(1e30), to_float32(-1e-30));  // far from the rest
  recs[6].input.pose.p.x() = std::numeric_limits<double>::quiet_NaN();                       // a fault: stored as 0
  recs[6].tool_p = Vec3(1, 2, 3);
  const std::string bytes = encode_chunk(0, recs, 100, 3, 3);
  ReplayChunkHeader h{};
  ASSERT_EQ(message_of(decode_chunk_header(bytes, h)), "");
  DecodedChunk d;
  ASSERT_EQ(message_of(decode_chunk_payload(h, std::string_view(bytes).substr(kReplayRecordHeaderSize), d, 3)), "");
  for (std::size_t i = 0; i < recs.size(); ++i) {
    if (i == 6) continue;
    EXPECT_TRUE(test::same_input(d.inputs[i], recs[i].input)) << "tick " << i;
  }
  EXPECT_TRUE(std::isnan(d.inputs[6].pose.p.x()));  // still a fault when replayed
}

TEST(ReplayFormatV3, DoublesThatAreAlmostFloat32RoundTripAsDoubles) {
  // Each of these differs from a float32 by one double ulp, or lies just outside float32's range:
  // one such value in a column keeps the whole column in doubles, exactly.
  const double almost[] = {
      std::nextafter(1.5, 2.0),
      std::nextafter(static_cast<double>(std::numeric_limits<float>::max()), 1e300),
      std::ldexp(1.0, -150),  // half the smallest float32 subnormal
      std::ldexp(3.0, -149),  // 1.5 times it: not a multiple
      std::numeric_limits<double>::denorm_min(),
      std::ldexp(1.0 + std::ldexp(1.0, -30), -127)};  // a float subnormal's range, one bit too many
  for (const double a : almost) {
    SCOPED_TRACE(a);
    expect_round_trip(test::records_with_odd_value(float32_record, a, 1, 0));
  }
}

TEST(ReplayFormatV3, GeneralDoublesAndMixedChunksRoundTripBitForBit) {
  std::vector<TickRecord> doubles, mixed;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    doubles.push_back(test::synthetic_record(k));
    TickRecord r = float32_record(k);
    r.input.pose.p.z() = doubles.back().input.pose.p.z();  // one column of doubles among float32 ones
    r.input.pose.q.w() = doubles.back().input.pose.q.w();
    mixed.push_back(r);
  }
  doubles[10].input.pose.p = Vec3(1e300, -1e-300, std::numeric_limits<double>::denorm_min());
  doubles[11].input.pose.p = Vec3(-1e300, 1e-300, -std::numeric_limits<double>::max());
  doubles[12].input.pose.q = Quat(0.5, 7, -3, 1e-9);  // not a unit quaternion
  expect_round_trip(doubles);
  expect_round_trip(mixed);
}

TEST(ReplayFormatV3, AVersion2FileStillReadsBitForBit) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 2500; ++k) recs.push_back(test::synthetic_record(k));
  const std::string v2 = file_of(recs, 2);
  const ReplayContents c = read_replay(v2, "v2.shreplay");
  ASSERT_TRUE(c.complete) << c.tail_message;
  EXPECT_EQ(c.header.format_version, 2);
  ASSERT_EQ(c.inputs.size(), recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) ASSERT_TRUE(test::same_input(c.inputs[i], recs[i].input)) << i;
  // The same chunks are not version-3 chunks: the file's version says how to read them.
  std::string as_v3 = v2;
  const std::string v3_header = file_of(recs, 3).substr(0, c.chunks.front().offset);
  ASSERT_EQ(v3_header.size(), c.chunks.front().offset);  // same configuration length
  as_v3.replace(0, v3_header.size(), v3_header);
  const ReplayContents wrong = read_replay(as_v3, "v2.shreplay");
  EXPECT_FALSE(wrong.complete && wrong.inputs.size() == recs.size() &&
               test::same_input(wrong.inputs[1], recs[1].input));
}

// The version-2 encoding kept for comparison (bench_replay, the size test below) is the one the
// old writer used: every golden's chunks, re-encoded from what they hold, are the same bytes.
TEST(ReplayFormatV3, Version2EncodingIsStillTheOldWritersByteForByte) {
  for (const char* name : {"follower-p1-UC", "handle-p3-FC6", "scripted-p2-FC6", "spline-scripted-p5-DFC6"}) {
    SCOPED_TRACE(name);
    const std::string path =
        std::string((std::string(sh::test::source_dir()) + "/replays/golden/")) + name + ".shreplay";
    const std::string bytes = read_file_bytes(path);
    const ReplayContents c = read_replay(bytes, path);
    std::vector<TickRecord> recs(c.inputs.size());
    for (std::size_t i = 0; i < recs.size(); ++i) recs[i].tick = i, recs[i].input = c.inputs[i];
    for (const Keyframe& k : c.keyframes) {
      TickRecord& r = recs[k.tick];
      r.state_hash = k.state_hash, r.tool_p = k.tool_p, r.wrench.force = k.force, r.wrench.torque = k.torque;
      r.separation_mm = k.separation_mm, r.phase = k.phase;
    }
    for (const ReplayChunkInfo& ch : c.chunks)
      EXPECT_EQ(encode_chunk(ch.index, std::span(recs).subspan(ch.first_tick, ch.tick_count),
                             c.header.keyframe_interval, 15, 2),
                bytes.substr(ch.offset, ch.size))
          << "chunk " << ch.index;
  }
}

// The decompressed payload of `chunk` in `file`.
std::string raw_payload(const std::string& file, const ReplayChunkInfo& chunk) {
  return test::chunk_raw_payload(std::string_view(file).substr(chunk.offset, chunk.size));
}

// `file` with `chunk`'s payload replaced by `raw` (test::chunk_with_raw_payload).
std::string with_payload(const std::string& file, const ReplayChunkInfo& chunk, const std::string& raw) {
  return file.substr(0, chunk.offset) +
         test::chunk_with_raw_payload(std::string_view(file).substr(chunk.offset, chunk.size), raw) +
         file.substr(chunk.offset + chunk.size);
}

// The first pose column's code byte of chunk 1 replaced by one version 3 does not define: the
// reader keeps chunk 0 and names chunk 1, its offset and the problem on one line.
TEST(ReplayFormatV3, AnUnknownColumnCodeIsAOneLineErrorWithTheOffset) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 3000; ++k) recs.push_back(float32_record(k));
  const std::string file = file_of(recs, 3);
  const ReplayContents good = read_replay(file, "v3.shreplay");
  ASSERT_TRUE(good.complete) << good.tail_message;
  const ReplayChunkInfo& chunk = good.chunks[1];
  std::string raw = raw_payload(file, chunk);
  ASSERT_EQ(raw[0] & 0xf0, 0x10);  // float32 …
  raw[0] = 0x2b;                   // … is now a flag version 3 does not have, predictor 11
  const ReplayContents c = read_replay(with_payload(file, chunk, raw), "v3.shreplay");
  EXPECT_FALSE(c.complete);
  EXPECT_EQ(c.inputs.size(), 1000U);  // chunk 0 is kept
  EXPECT_EQ(c.tail_message, "v3.shreplay: corrupt at offset " + std::to_string(chunk.offset) +
                                " (chunk 1): payload ends inside the poses or names an unknown predictor");
  EXPECT_EQ(c.tail_message.find('\n'), std::string::npos);
}

// Any damage to a version-3 payload that the checksums do not see (bytes changed, cut or added
// before compression) is refused or decodes to some finite poses: never a crash, never more or
// fewer ticks than the header says.
TEST(ReplayFormatV3, ADamagedPayloadIsRefusedOrDecodesToFinitePoses) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 1000; ++k) recs.push_back(k < 500 ? float32_record(k) : test::synthetic_record(k));
  const std::string file = file_of(recs, 3);
  const ReplayContents good = read_replay(file, "v3.shreplay");
  ASSERT_TRUE(good.complete) << good.tail_message;
  const std::string raw = raw_payload(file, good.chunks[0]);
  Rng rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    std::string bad = raw;
    const auto at = static_cast<std::size_t>(rng.uniform() * static_cast<double>(raw.size()));
    if (trial % 3 == 0) bad[at] = static_cast<char>(rng.uniform() * 256.0);
    if (trial % 3 == 1) bad.erase(at, 1 + static_cast<std::size_t>(rng.uniform() * 16.0));
    if (trial % 3 == 2) bad.insert(at, std::string(1 + static_cast<std::size_t>(rng.uniform() * 16.0), '\x7f'));
    if (bad.empty()) continue;
    const ReplayContents c = read_replay(with_payload(file, good.chunks[0], bad), "v3.shreplay");
    if (c.inputs.empty()) {
      EXPECT_NE(c.tail_message.find("(chunk 0): "), std::string::npos) << trial << ": " << c.tail_message;
      continue;
    }
    ASSERT_EQ(c.inputs.size(), recs.size()) << trial;
    for (const TickInput& in : c.inputs)
      ASSERT_TRUE(std::isfinite(in.pose.p.x()) || std::isnan(in.pose.q.w())) << trial;
  }
}

// 10 s of the follower on pathway 2 driving a session, its tool poses rounded to float32 as a
// W5D delivers them (or left as doubles), with the session's real keyframes.
std::vector<TickRecord> follower_session(bool float32) {
  SessionConfig c;
  c.pathway = load_pathway_spec(builtin_pathway_path(2, (std::string(sh::test::source_dir()) + "/assets")));
  c.rules.timeout_s = 1e9;
  Session s(c);
  PathFollower f(FollowerSettings{}, 3);
  std::vector<TickRecord> recs;
  TickInput in;
  for (int k = 0; k < 10000; ++k) {
    in.pose = f.next(s.pathway(), 0.001);
    if (float32) {
      Pose& p = in.pose;
      p.p = Vec3(to_float32(p.p.x()), to_float32(p.p.y()), to_float32(p.p.z()));
      p.q = Quat(to_float32(p.q.w()), to_float32(p.q.x()), to_float32(p.q.y()), to_float32(p.q.z()));
    }
    recs.push_back(make_tick_record(in, s.step(in)));
  }
  return recs;
}

// Sizes, not times. 10 s of W5D-like input (every pose coordinate float32): a smooth motion takes
// at most half the bytes of the same ticks in version 2, and the follower (whose motion has
// filtered noise in it) at most half of what its full-precision recording took in version 2 and
// about 0.54 of the same float32 ticks in version 2. The follower's doubles are smaller too.
TEST(ReplayFormatV3, AFloat32RecordingTakesAtMostHalfOfVersion2sBytes) {
  std::vector<TickRecord> smooth;
  for (std::uint64_t k = 0; k < 10000; ++k) smooth.push_back(float32_record(k));
  EXPECT_LE(2 * file_of(smooth, 3).size(), file_of(smooth, 2).size());

  const std::vector<TickRecord> floats = follower_session(true), doubles = follower_session(false);
  const std::size_t v3 = file_of(floats, 3).size(), v2 = file_of(floats, 2).size();
  const std::size_t v3_doubles = file_of(doubles, 3).size(), v2_doubles = file_of(doubles, 2).size();
  EXPECT_LE(2 * v3, v2_doubles) << v3 << " bytes in v3, " << v2_doubles << " as doubles in v2";
  EXPECT_LE(static_cast<double>(v3), 0.56 * static_cast<double>(v2)) << v3 << " bytes in v3, " << v2 << " in v2";
  EXPECT_LT(v3_doubles, v2_doubles);
}

}  // namespace
}  // namespace sh
