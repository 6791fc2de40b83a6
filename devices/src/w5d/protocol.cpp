#include "steadyhand/devices/w5d/protocol.hpp"

#include <bit>
#include <cstring>

namespace sh::w5d {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
void put_f32(std::uint8_t* p, float v) noexcept { put_u32(p, std::bit_cast<std::uint32_t>(v)); }
std::uint16_t get_u16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
float get_f32(const std::uint8_t* p) noexcept { return std::bit_cast<float>(get_u32(p)); }

/// Writes the header of a packet with `len` payload bytes; false when it does not fit.
bool put_header(Cmd cmd, std::size_t len, OutBytes out) noexcept {
  if (len > kMaxPayload || out.size() < kHeaderSize + len) return false;
  put_u16(out.data(), static_cast<std::uint16_t>(cmd));
  put_u16(out.data() + 2, static_cast<std::uint16_t>(len));
  return true;
}

/// The header, the command and the exact payload size, in that order.
DecodeError expect(Bytes in, Cmd cmd, std::size_t len) noexcept {
  Header h;
  if (const DecodeError e = decode_header(in, h); e != DecodeError::None) return e;
  if (h.cmd != static_cast<std::uint16_t>(cmd)) return DecodeError::WrongCmd;
  if (h.len != len) return DecodeError::WrongSize;
  return DecodeError::None;
}

}  // namespace

const char* decode_error_name(DecodeError e) noexcept {
  switch (e) {
    case DecodeError::None:
      return "none";
    case DecodeError::Truncated:
      return "truncated";
    case DecodeError::TooLong:
      return "too-long";
    case DecodeError::LengthMismatch:
      return "length-mismatch";
    case DecodeError::WrongCmd:
      return "wrong-cmd";
    case DecodeError::WrongSize:
      return "wrong-size";
    case DecodeError::BadCode:
      return "bad-code";
  }
  return "?";
}

const char* cmd_name(std::uint16_t cmd) noexcept {
  switch (static_cast<Cmd>(cmd)) {
    case Cmd::Home:
      return "HOME";
    case Cmd::Status:
      return "STATUS";
    case Cmd::Disable:
      return "DISABLE";
    case Cmd::EnableFc:
      return "ENABLE_FC";
    case Cmd::DataFc:
      return "DATA_FC";
    case Cmd::GetData:
      return "GET_DATA";
    case Cmd::SetFreq:
      return "SET_FREQ";
    case Cmd::Discover:
      return "DISCOVER";
    case Cmd::EnableTc:
      return "ENABLE_TC";
    case Cmd::DataTc:
      return "DATA_TC";
    case Cmd::DisplayEnc:
      return "DISPLAY_ENC";
    case Cmd::Data:
      return "DATA";
    case Cmd::Nack:
      return "NACK";
    case Cmd::StatusReply:
      return "STATUS";
    case Cmd::DiscoverReply:
      return "DISCOVER";
    case Cmd::Ack:
      return "ACK";
  }
  return "unknown";
}

DecodeError decode_header(Bytes in, Header& out) noexcept {
  if (in.size() < kHeaderSize) return DecodeError::Truncated;
  out.cmd = get_u16(in.data());
  out.len = get_u16(in.data() + 2);
  if (out.len > kMaxPayload) return DecodeError::TooLong;
  if (in.size() != kHeaderSize + out.len) return DecodeError::LengthMismatch;
  return DecodeError::None;
}

std::size_t encode_empty(Cmd cmd, OutBytes out) noexcept { return put_header(cmd, 0, out) ? kHeaderSize : 0; }

std::size_t encode_data_fc(std::span<const float> forces, OutBytes out) noexcept {
  if (forces.size() > kMaxTaskForces) return 0;
  const std::size_t len = 4 * forces.size();
  if (!put_header(Cmd::DataFc, len, out)) return 0;
  for (std::size_t i = 0; i < forces.size(); ++i) put_f32(out.data() + kHeaderSize + 4 * i, forces[i]);
  return kHeaderSize + len;
}

std::size_t encode_set_freq(std::uint32_t hz, OutBytes out) noexcept {
  if (!put_header(Cmd::SetFreq, 4, out)) return 0;
  put_u32(out.data() + kHeaderSize, hz);
  return kHeaderSize + 4;
}

std::size_t encode_data(const DataPayload& d, OutBytes out) noexcept {
  if (!put_header(Cmd::Data, kDataPayloadSize, out)) return 0;
  std::uint8_t* p = out.data() + kHeaderSize;
  for (float v : d.pos) put_f32(p, v), p += 4;
  for (float v : d.orr) put_f32(p, v), p += 4;
  for (float v : d.posdot) put_f32(p, v), p += 4;
  for (float v : d.omega) put_f32(p, v), p += 4;
  return kDataPacketSize;
}

std::size_t encode_status(const StatusPayload& s, OutBytes out) noexcept {
  if (!put_header(Cmd::StatusReply, kStatusPayloadSize, out)) return 0;
  std::uint8_t* p = out.data() + kHeaderSize;
  std::memcpy(p, s.device_type.data(), 32);
  std::memcpy(p + 32, s.device_name.data(), 32);
  put_u32(p + 64, s.serial_no);
  put_u32(p + 68, s.state);
  put_u32(p + 72, s.homed);
  put_u32(p + 76, s.faultvector);
  return kStatusPacketSize;
}

std::size_t encode_ack(AckCode code, OutBytes out) noexcept {
  if (!put_header(Cmd::Ack, 1, out)) return 0;
  out[kHeaderSize] = static_cast<std::uint8_t>(code);
  return kHeaderSize + 1;
}

std::size_t encode_nack(NackCode code, OutBytes out) noexcept {
  if (!put_header(Cmd::Nack, 1, out)) return 0;
  out[kHeaderSize] = static_cast<std::uint8_t>(code);
  return kHeaderSize + 1;
}

DecodeError decode_empty(Bytes in, Cmd cmd) noexcept { return expect(in, cmd, 0); }

DecodeError decode_data_fc(Bytes in, std::array<float, kMaxTaskForces>& out, std::size_t& n) noexcept {
  Header h;
  if (const DecodeError e = decode_header(in, h); e != DecodeError::None) return e;
  if (h.cmd != static_cast<std::uint16_t>(Cmd::DataFc)) return DecodeError::WrongCmd;
  if (h.len % 4 != 0 || h.len > 4 * kMaxTaskForces) return DecodeError::WrongSize;
  n = h.len / 4;
  out.fill(0.0f);
  for (std::size_t i = 0; i < n; ++i) out[i] = get_f32(in.data() + kHeaderSize + 4 * i);
  return DecodeError::None;
}

DecodeError decode_set_freq(Bytes in, std::uint32_t& hz) noexcept {
  if (const DecodeError e = expect(in, Cmd::SetFreq, 4); e != DecodeError::None) return e;
  hz = get_u32(in.data() + kHeaderSize);
  return DecodeError::None;
}

DecodeError decode_data(Bytes in, DataPayload& out) noexcept {
  if (const DecodeError e = expect(in, Cmd::Data, kDataPayloadSize); e != DecodeError::None) return e;
  const std::uint8_t* p = in.data() + kHeaderSize;
  for (float& v : out.pos) v = get_f32(p), p += 4;
  for (float& v : out.orr) v = get_f32(p), p += 4;
  for (float& v : out.posdot) v = get_f32(p), p += 4;
  for (float& v : out.omega) v = get_f32(p), p += 4;
  return DecodeError::None;
}

DecodeError decode_status(Bytes in, StatusPayload& out) noexcept {
  if (const DecodeError e = expect(in, Cmd::StatusReply, kStatusPayloadSize); e != DecodeError::None) return e;
  const std::uint8_t* p = in.data() + kHeaderSize;
  std::memcpy(out.device_type.data(), p, 32);
  std::memcpy(out.device_name.data(), p + 32, 32);
  out.serial_no = get_u32(p + 64);
  out.state = get_u32(p + 68);
  out.homed = get_u32(p + 72);
  out.faultvector = get_u32(p + 76);
  return DecodeError::None;
}

DecodeError decode_ack(Bytes in, AckCode& out) noexcept {
  if (const DecodeError e = expect(in, Cmd::Ack, 1); e != DecodeError::None) return e;
  const std::uint8_t c = in[kHeaderSize];
  if (c > static_cast<std::uint8_t>(AckCode::FreqChanged)) return DecodeError::BadCode;
  out = static_cast<AckCode>(c);
  return DecodeError::None;
}

DecodeError decode_nack(Bytes in, NackCode& out) noexcept {
  if (const DecodeError e = expect(in, Cmd::Nack, 1); e != DecodeError::None) return e;
  const std::uint8_t c = in[kHeaderSize];
  if (c > static_cast<std::uint8_t>(NackCode::UnknownPacket)) return DecodeError::BadCode;
  out = static_cast<NackCode>(c);
  return DecodeError::None;
}

void status_text(const std::array<std::uint8_t, 32>& field, char (&out)[33]) noexcept {
  std::size_t i = 0;
  for (; i < field.size() && field[i] != 0; ++i) {
    const std::uint8_t c = field[i];
    out[i] = (c >= 0x20 && c < 0x7F) ? static_cast<char>(c) : '?';  // printable ASCII only
  }
  out[i] = '\0';
}

void set_status_text(std::array<std::uint8_t, 32>& field, const char* text) noexcept {
  field.fill(0);
  for (std::size_t i = 0; i < field.size() && text[i] != '\0'; ++i) field[i] = static_cast<std::uint8_t>(text[i]);
}

}  // namespace sh::w5d
