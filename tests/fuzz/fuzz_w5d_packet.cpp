// libFuzzer target: the W5D packet decoders (devices/w5d/protocol), both directions. Whatever a
// decoder accepts must encode back to exactly the bytes it was decoded from: nothing in a packet
// is ignored or misread.
#include "steadyhand/devices/w5d/protocol.hpp"

#include <array>
#include <cstdlib>
#include <cstring>
#include <span>

namespace {

using namespace sh::w5d;

void same(std::span<const std::uint8_t> in, const std::array<std::uint8_t, kMaxPacket>& out, std::size_t n) {
  if (n == 0 || n != in.size() || std::memcmp(in.data(), out.data(), n) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  Header h;
  if (decode_header(in, h) != DecodeError::None) return 0;
  std::array<std::uint8_t, kMaxPacket> out{};
  DataPayload d;
  StatusPayload st;
  AckCode ack{};
  NackCode nack{};
  std::uint32_t hz = 0;
  std::array<float, kMaxTaskForces> f{};
  std::size_t n = 0;
  if (decode_data(in, d) == DecodeError::None) same(in, out, encode_data(d, out));
  if (decode_status(in, st) == DecodeError::None) same(in, out, encode_status(st, out));
  if (decode_ack(in, ack) == DecodeError::None) same(in, out, encode_ack(ack, out));
  if (decode_nack(in, nack) == DecodeError::None) same(in, out, encode_nack(nack, out));
  if (decode_set_freq(in, hz) == DecodeError::None) same(in, out, encode_set_freq(hz, out));
  if (decode_data_fc(in, f, n) == DecodeError::None) {
    if (n > kMaxTaskForces) std::abort();
    same(in, out, encode_data_fc(std::span<const float>(f.data(), n), out));
  }
  for (const Cmd c : {Cmd::Home, Cmd::Status, Cmd::Disable, Cmd::EnableFc, Cmd::GetData, Cmd::Discover})
    if (decode_empty(in, c) == DecodeError::None) same(in, out, encode_empty(c, out));
  return 0;
}
