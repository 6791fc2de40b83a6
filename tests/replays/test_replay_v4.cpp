// Format version 4: a pose column whose values are all multiples of one power of two (a hand
// target quantised to a device's resolution) is stored as those integer multiples; every value
// still round-trips bit for bit, a column with one value off the grid falls back to version 3's
// codes, a version-3 reader's rules refuse a grid code, and a damaged grid column is refused.
#include "replay_test_support.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sh {
namespace {

using test::message_of;

// v rounded to the nearest multiple of 2^-e (+0 for a zero).
double on_grid(double v, int e) { return std::ldexp(std::round(std::ldexp(v, e)), -e) + 0.0; }

// The synthetic record of tick k with its position on a 2^-10 mm grid and its quaternion on a
// 2^-21 grid: about 1 µm and 1 µrad, as the scripted participant quantises its hand target.
TickRecord grid_record(std::uint64_t k) {
  TickRecord r = test::synthetic_record(k);
  Pose& p = r.input.pose;
  p.p = Vec3(on_grid(p.p.x(), 10), on_grid(p.p.y(), 10), on_grid(p.p.z(), 10));
  p.q = Quat(on_grid(p.q.w(), 21), on_grid(p.q.x(), 21), on_grid(p.q.y(), 21), on_grid(p.q.z(), 21));
  r.tool_p = p.p;
  return r;
}

DecodedChunk decoded(const std::string& bytes, std::uint16_t version, std::string* message = nullptr) {
  ReplayChunkHeader h{};
  EXPECT_EQ(message_of(decode_chunk_header(bytes, h)), "");
  DecodedChunk d;
  const std::string m =
      message_of(decode_chunk_payload(h, std::string_view(bytes).substr(kReplayRecordHeaderSize), d, version));
  if (message) *message = m;
  return d;
}

// Encodes and decodes `recs` as one version-4 chunk and expects every input back bit for bit.
void expect_round_trip(const std::vector<TickRecord>& recs) { test::expect_round_trip(recs, 4); }

TEST(ReplayFormatV4, GridColumnsRoundTripBitForBitInFewerBytes) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 1000; ++k) recs.push_back(grid_record(k));
  recs[7].input.pose.p = Vec3(0.0, -std::ldexp(1.0, 30), std::ldexp(1.0, -10));  // zero, far, one step
  recs[8].input.pose.q = Quat(-1, 0, 0, 0);                                      // a sign flip of w
  expect_round_trip(recs);
  const std::string v4 = encode_chunk(0, recs, 100, 15, 4), v3 = encode_chunk(0, recs, 100, 15, 3);
  const std::string raw = test::chunk_raw_payload(v4);
  EXPECT_EQ(static_cast<unsigned char>(raw[0]) & 0xf0, 0x20) << "x is a grid column";
  EXPECT_EQ(raw[1], 10) << "on the 2^-10 grid";
  // This chunk's keyframes and noisy x weigh much; the study's sizes are bench_replay's BytesPerTick.
  EXPECT_LT(v4.size(), v3.size()) << v4.size() << " bytes in v4, " << v3.size() << " in v3";
}

TEST(ReplayFormatV4, AValueOffTheGridKeepsItsColumnInVersion3sCodes) {
  const double off[] = {-0.0,  // k·2^-e decodes to +0: not the same bits
                        1.0 / 3.0,
                        std::ldexp(1.0, -41),
                        std::ldexp(1.0, 53),
                        std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::denorm_min()};
  for (const double v : off) {
    SCOPED_TRACE(v);
    const std::vector<TickRecord> recs = test::records_with_odd_value(grid_record, v, 0, 1);
    expect_round_trip(recs);
    EXPECT_EQ(static_cast<unsigned char>(test::chunk_raw_payload(encode_chunk(0, recs, 100, 3, 4))[0]) & 0x20, 0)
        << "x is not a grid";
  }
}

TEST(ReplayFormatV4, AGridTakesAColumnOnlyWithStrictlyFewerBits) {
  // A column of zeros costs no bits either way: version 3's code keeps it (order 1). The grid
  // coding is searched first and the version-3 search stops once it cannot win, so the tie is
  // where a stop too early would show.
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 700; ++k) {
    recs.push_back(grid_record(k));
    recs.back().input.pose.p.x() = 0.0;
  }
  expect_round_trip(recs);
  const std::string raw = test::chunk_raw_payload(encode_chunk(0, recs, 100, 3, 4));
  EXPECT_EQ(static_cast<unsigned char>(raw[0]), 0x11) << "x: float32 (zero is one), order 1";
  // y, the next column (x took a code byte and 4 byte planes), is on the grid with fewer bits.
  EXPECT_EQ(static_cast<unsigned char>(raw[1 + 4 * recs.size()]) & 0xf0, 0x20) << "y is a grid column";
}

TEST(ReplayFormatV4, AGridCodeIsNotVersion3sAndADamagedOneIsRefused) {
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < 500; ++k) recs.push_back(grid_record(k));
  const std::string bytes = encode_chunk(0, recs, 100, 3, 4);
  std::string m;
  decoded(bytes, 3, &m);
  EXPECT_EQ(m, "payload ends inside the poses or names an unknown predictor");
  const std::string raw = test::chunk_raw_payload(bytes);
  ASSERT_EQ(static_cast<unsigned char>(raw[0]) & 0xf0, 0x20);
  const auto refused = [&](std::size_t at, char byte) {
    std::string bad = raw;
    bad[at] = byte;
    std::string why;
    decoded(test::chunk_with_raw_payload(bytes, bad), 4, &why);
    return why == "payload ends inside the poses or names an unknown predictor";
  };
  EXPECT_TRUE(refused(0, 0x20)) << "order 0";
  EXPECT_TRUE(refused(0, 0x2a)) << "order 10";
  EXPECT_TRUE(refused(0, 0x31)) << "grid and float32 at once";
  EXPECT_TRUE(refused(1, 41)) << "a grid finer than 2^-40";
  // A residual that takes a multiple beyond 2^53 (the top byte plane of the first tick).
  EXPECT_TRUE(refused(2 + 7 * recs.size(), 0x7f)) << "a multiple out of range";
  std::string fine;
  decoded(bytes, 4, &fine);
  EXPECT_EQ(fine, "");
}

}  // namespace
}  // namespace sh
