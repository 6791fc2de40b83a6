// W5D packets: byte layout, round trips, and every malformed case rejected.
#include "steadyhand/devices/w5d/protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <vector>

namespace sh::w5d {
namespace {

using Buf = std::array<std::uint8_t, kMaxPacket>;

std::span<const std::uint8_t> view(const Buf& b, std::size_t n) { return std::span(b.data(), n); }

TEST(W5dProtocol, HeaderIsLittleEndianCmdThenLen) {
  Buf b{};
  const std::array<float, 6> f{1.0f, 0, 0, 0, 0, 0};
  ASSERT_EQ(encode_data_fc(f, b), kDataFcPacketSize);
  EXPECT_EQ(b[0], 0x44);
  EXPECT_EQ(b[1], 0x00);
  EXPECT_EQ(b[2], 24);
  EXPECT_EQ(b[3], 0);
  // 1.0f = 0x3F800000, little-endian.
  EXPECT_EQ(b[4], 0x00);
  EXPECT_EQ(b[5], 0x00);
  EXPECT_EQ(b[6], 0x80);
  EXPECT_EQ(b[7], 0x3F);
}

TEST(W5dProtocol, SetFreqCarriesTheRateAsUint32) {
  Buf b{};
  ASSERT_EQ(encode_set_freq(1000, b), 8u);
  EXPECT_EQ(b[0], 0x46);
  EXPECT_EQ(b[4], 0xE8);
  EXPECT_EQ(b[5], 0x03);
  std::uint32_t hz = 0;
  EXPECT_EQ(decode_set_freq(view(b, 8), hz), DecodeError::None);
  EXPECT_EQ(hz, 1000u);
}

TEST(W5dProtocol, DataRoundTripsBitForBit) {
  DataPayload d;
  for (std::size_t i = 0; i < 3; ++i) {
    d.pos[i] = 1.5f * static_cast<float>(i) - 100.25f;
    d.posdot[i] = -3.0f * static_cast<float>(i);
    d.omega[i] = 0.125f + static_cast<float>(i);
  }
  for (std::size_t i = 0; i < 9; ++i) d.orr[i] = static_cast<float>(i) / 9.0f;
  Buf b{};
  ASSERT_EQ(encode_data(d, b), kDataPacketSize);
  EXPECT_EQ(kDataPacketSize, 76u);
  DataPayload e;
  ASSERT_EQ(decode_data(view(b, kDataPacketSize), e), DecodeError::None);
  EXPECT_EQ(std::memcmp(&d, &e, sizeof d), 0);
}

TEST(W5dProtocol, StatusRoundTripsWithTextFields) {
  StatusPayload s;
  set_status_text(s.device_type, "W5D");
  set_status_text(s.device_name, "a name that is longer than thirty-two bytes");
  s.serial_no = 0x01020304;
  s.state = 2;
  s.homed = 1;
  s.faultvector = 0x80000001u;
  Buf b{};
  ASSERT_EQ(encode_status(s, b), kStatusPacketSize);
  EXPECT_EQ(b[4 + 64], 0x04);  // serial, little-endian
  StatusPayload t;
  ASSERT_EQ(decode_status(view(b, kStatusPacketSize), t), DecodeError::None);
  EXPECT_EQ(t.serial_no, s.serial_no);
  EXPECT_EQ(t.state, 2u);
  EXPECT_EQ(t.homed, 1u);
  EXPECT_EQ(t.faultvector, 0x80000001u);
  char text[33];
  status_text(t.device_type, text);
  EXPECT_STREQ(text, "W5D");
  status_text(t.device_name, text);
  EXPECT_STREQ(text, "a name that is longer than thirt");  // 32 bytes, no terminator on the wire
}

TEST(W5dProtocol, DataFcCarriesUpToEightForces) {
  Buf b{};
  std::array<float, 8> eight{1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_EQ(encode_data_fc(eight, b), 4u + 32u);
  std::array<float, kMaxTaskForces> out{};
  std::size_t n = 0;
  ASSERT_EQ(decode_data_fc(view(b, 36), out, n), DecodeError::None);
  EXPECT_EQ(n, 8u);
  EXPECT_EQ(out[7], 8.0f);
  std::array<float, 9> nine{};
  EXPECT_EQ(encode_data_fc(nine, b), 0u);
}

TEST(W5dProtocol, AckAndNackCodesRoundTrip) {
  Buf b{};
  for (AckCode c : {AckCode::StateChanged, AckCode::Homed, AckCode::FreqChanged}) {
    ASSERT_EQ(encode_ack(c, b), 5u);
    AckCode d{};
    ASSERT_EQ(decode_ack(view(b, 5), d), DecodeError::None);
    EXPECT_EQ(d, c);
  }
  for (NackCode c : {NackCode::NullPacket, NackCode::LengthError, NackCode::StateChange, NackCode::UnknownPacket}) {
    ASSERT_EQ(encode_nack(c, b), 5u);
    NackCode d{};
    ASSERT_EQ(decode_nack(view(b, 5), d), DecodeError::None);
    EXPECT_EQ(d, c);
  }
}

TEST(W5dProtocol, RejectsDatagramsShorterThanTheHeader) {
  Buf b{};
  encode_empty(Cmd::Status, b);
  Header h;
  for (std::size_t n = 0; n < kHeaderSize; ++n) EXPECT_EQ(decode_header(view(b, n), h), DecodeError::Truncated);
  EXPECT_EQ(decode_empty(view(b, 4), Cmd::Status), DecodeError::None);
}

TEST(W5dProtocol, RejectsALenThatDisagreesWithTheDatagram) {
  DataPayload d;
  Buf b{};
  encode_data(d, b);
  DataPayload e;
  EXPECT_EQ(decode_data(view(b, kDataPacketSize - 1), e), DecodeError::LengthMismatch);
  std::array<std::uint8_t, kMaxPacket + 1> big{};
  std::memcpy(big.data(), b.data(), kDataPacketSize);
  EXPECT_EQ(decode_data(std::span(big.data(), kDataPacketSize + 1), e), DecodeError::LengthMismatch);
}

TEST(W5dProtocol, RejectsLenAbove256) {
  std::vector<std::uint8_t> b(kHeaderSize + 257, 0);
  b[0] = 0x80;
  b[2] = 0x01;  // len = 257
  b[3] = 0x01;
  Header h;
  EXPECT_EQ(decode_header(b, h), DecodeError::TooLong);
}

TEST(W5dProtocol, RejectsTheWrongCommand) {
  Buf b{};
  const std::size_t n = encode_ack(AckCode::Homed, b);
  DataPayload d;
  EXPECT_EQ(decode_data(view(b, n), d), DecodeError::WrongCmd);
  NackCode c{};
  EXPECT_EQ(decode_nack(view(b, n), c), DecodeError::WrongCmd);
  StatusPayload s;
  EXPECT_EQ(decode_status(view(b, n), s), DecodeError::WrongCmd);
  EXPECT_EQ(decode_empty(view(b, n), Cmd::Home), DecodeError::WrongCmd);
}

TEST(W5dProtocol, RejectsAConsistentPacketOfTheWrongSize) {
  // A DATA packet whose header and datagram agree on a payload 4 bytes short.
  DataPayload d;
  Buf b{};
  encode_data(d, b);
  b[2] = static_cast<std::uint8_t>(kDataPayloadSize - 4);
  DataPayload e;
  EXPECT_EQ(decode_data(view(b, kDataPacketSize - 4), e), DecodeError::WrongSize);
  // STATUS one byte long, an ACK with two code bytes, SET_FREQ with 2 bytes.
  StatusPayload s;
  encode_status(s, b);
  b[2] = static_cast<std::uint8_t>(kStatusPayloadSize - 1);
  EXPECT_EQ(decode_status(view(b, kStatusPacketSize - 1), s), DecodeError::WrongSize);
  encode_ack(AckCode::Homed, b);
  b[2] = 2;
  AckCode a{};
  EXPECT_EQ(decode_ack(view(b, 6), a), DecodeError::WrongSize);
  encode_set_freq(1000, b);
  b[2] = 2;
  std::uint32_t hz = 0;
  EXPECT_EQ(decode_set_freq(view(b, 6), hz), DecodeError::WrongSize);
  // A STATUS request with a payload, and DATA_FC whose length is not whole floats or too long.
  encode_empty(Cmd::Status, b);
  b[2] = 1;
  EXPECT_EQ(decode_empty(view(b, 5), Cmd::Status), DecodeError::WrongSize);
  std::array<float, 6> f{};
  encode_data_fc(f, b);
  b[2] = 23;
  std::array<float, kMaxTaskForces> out{};
  std::size_t n = 0;
  EXPECT_EQ(decode_data_fc(view(b, 27), out, n), DecodeError::WrongSize);
  std::vector<std::uint8_t> long_fc(4 + 36, 0);
  long_fc[0] = 0x44;
  long_fc[2] = 36;
  EXPECT_EQ(decode_data_fc(long_fc, out, n), DecodeError::WrongSize);
}

TEST(W5dProtocol, RejectsUnknownAckAndNackCodes) {
  Buf b{};
  encode_ack(AckCode::Homed, b);
  b[4] = 3;
  AckCode a{};
  EXPECT_EQ(decode_ack(view(b, 5), a), DecodeError::BadCode);
  encode_nack(NackCode::StateChange, b);
  b[4] = 4;
  NackCode c{};
  EXPECT_EQ(decode_nack(view(b, 5), c), DecodeError::BadCode);
}

TEST(W5dProtocol, EncodingIntoATooSmallBufferWritesNothing) {
  std::array<std::uint8_t, 10> small{};
  DataPayload d;
  EXPECT_EQ(encode_data(d, small), 0u);
  StatusPayload s;
  EXPECT_EQ(encode_status(s, small), 0u);
  std::array<std::uint8_t, 3> tiny{};
  EXPECT_EQ(encode_empty(Cmd::Home, tiny), 0u);
}

TEST(W5dProtocol, NonPrintableStatusTextIsReplaced) {
  std::array<std::uint8_t, 32> f{};
  f[0] = 'A';
  f[1] = 0x07;
  f[2] = 0xFF;
  f[3] = 'B';
  char out[33];
  status_text(f, out);
  EXPECT_STREQ(out, "A??B");
}

TEST(W5dProtocol, NamesCommandsAndErrors) {
  EXPECT_STREQ(cmd_name(0x0044), "DATA_FC");
  EXPECT_STREQ(cmd_name(0x0080), "DATA");
  EXPECT_STREQ(cmd_name(0x1234), "unknown");
  EXPECT_STREQ(decode_error_name(DecodeError::WrongSize), "wrong-size");
}

}  // namespace
}  // namespace sh::w5d
