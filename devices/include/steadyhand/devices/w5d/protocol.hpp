#pragma once
/// The Entact W5D's UDP protocol, written from the public facts in
/// shared/reference/w5d-protocol.md: constants, payload layouts and strict encode/decode.
/// Every packet is `uint16 cmd, uint16 len, uint8 payload[len]` (len ≤ 256), little-endian and
/// packed. Encoding writes bytes explicitly (no struct punning), so it is independent of the host's
/// byte order and padding. Every function here is noexcept and allocation-free (safe at 1 kHz).
/// Units: mm, N, N·mm, rad, s.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace sh::w5d {

/// UDP port the device listens on.
inline constexpr std::uint16_t kDevicePort = 55556;
/// UDP port the host binds for discovery.
inline constexpr std::uint16_t kDiscoveryPort = 55555;
/// First UDP port of the per-device host sockets (one per device, upward).
inline constexpr std::uint16_t kHostPortBase = 55560;
/// Discovery collects STATUS replies until no reply came for this long, ms.
inline constexpr int kDiscoveryTimeoutMs = 100;
/// At most this many devices are discovered.
inline constexpr int kMaxDevices = 16;

inline constexpr std::size_t kHeaderSize = 4;    ///< cmd + len, bytes
inline constexpr std::size_t kMaxPayload = 256;  ///< largest len, bytes
inline constexpr std::size_t kMaxPacket = kHeaderSize + kMaxPayload;
inline constexpr std::size_t kMaxTaskForces = 8;  ///< DATA_FC carries n ≤ 8 float32
inline constexpr std::size_t kW5dTaskForces = 6;  ///< the W5D uses 6: Fx, Fy, Fz (N), Tx, Ty, Tz (N·mm)

/// Command codes (host → device 0x004x, device → host 0x008x).
enum class Cmd : std::uint16_t {
  Home = 0x0040,         ///< no payload → ACK Homed
  Status = 0x0041,       ///< no payload → STATUS
  Disable = 0x0042,      ///< no payload → ACK StateChanged
  EnableFc = 0x0043,     ///< task-space force control; no payload → ACK StateChanged
  DataFc = 0x0044,       ///< float32 task_force[n] → DATA
  GetData = 0x0045,      ///< no payload → DATA
  SetFreq = 0x0046,      ///< uint32 Hz → ACK FreqChanged
  Discover = 0x0047,     ///< no payload → DISCOVER
  EnableTc = 0x0048,     ///< joint torque control (not used by steadyhand)
  DataTc = 0x0049,       ///< joint torques (not used by steadyhand)
  DisplayEnc = 0x004A,   ///< no reply
  Data = 0x0080,         ///< DataPayload
  Nack = 0x0081,         ///< uint8 NackCode
  StatusReply = 0x0082,  ///< StatusPayload
  DiscoverReply = 0x0083,
  Ack = 0x0084,  ///< uint8 AckCode
};

enum class NackCode : std::uint8_t { NullPacket = 0, LengthError = 1, StateChange = 2, UnknownPacket = 3 };
enum class AckCode : std::uint8_t { StateChanged = 0, Homed = 1, FreqChanged = 2 };
/// STATUS `state`.
enum class State : std::uint32_t { Disabled = 0, ForceControl = 2, TorqueControl = 4 };

/// Firmware servo-loop rates SET_FREQ accepts, Hz.
inline constexpr std::uint32_t kMinFreqHz = 100;
inline constexpr std::uint32_t kMaxFreqHz = 5000;

/// DATA payload: the tool pose and its velocity, device frame.
struct DataPayload {
  std::array<float, 3> pos{};     ///< mm
  std::array<float, 9> orr{};     ///< rotation matrix, row-major R11…R33; columns = tool axes
  std::array<float, 3> posdot{};  ///< mm/s
  std::array<float, 3> omega{};   ///< rad/s
};
inline constexpr std::size_t kDataPayloadSize = 4 * (3 + 9 + 3 + 3);
static_assert(kDataPayloadSize == 72);
static_assert(sizeof(DataPayload) == kDataPayloadSize, "DataPayload must have no padding");

/// STATUS payload.
struct StatusPayload {
  std::array<std::uint8_t, 32> device_type{};  ///< NUL-padded text
  std::array<std::uint8_t, 32> device_name{};  ///< NUL-padded text
  std::uint32_t serial_no = 0;
  std::uint32_t state = 0;        ///< State
  std::uint32_t homed = 0;        ///< 1 = homed
  std::uint32_t faultvector = 0;  ///< 0 = no fault
};
inline constexpr std::size_t kStatusPayloadSize = 32 + 32 + 4 * 4;
static_assert(kStatusPayloadSize == 80);
static_assert(sizeof(StatusPayload) == kStatusPayloadSize, "StatusPayload must have no padding");

inline constexpr std::size_t kDataPacketSize = kHeaderSize + kDataPayloadSize;      // 76
inline constexpr std::size_t kStatusPacketSize = kHeaderSize + kStatusPayloadSize;  // 84
inline constexpr std::size_t kDataFcPacketSize = kHeaderSize + 4 * kW5dTaskForces;  // 28
static_assert(kDataPacketSize <= kMaxPacket && kStatusPacketSize <= kMaxPacket);

/// Why a datagram was rejected.
enum class DecodeError : std::uint8_t {
  None = 0,
  Truncated,       ///< shorter than the 4-byte header
  TooLong,         ///< len > 256
  LengthMismatch,  ///< len disagrees with the datagram's size
  WrongCmd,        ///< not the command expected
  WrongSize,       ///< the payload size is not the one of this command
  BadCode,         ///< an ACK/NACK code or field value outside the protocol
};
/// A short lower-case name ("wrong-size", …).
const char* decode_error_name(DecodeError e) noexcept;
/// The protocol name of a command ("DATA_FC", …), or "unknown".
const char* cmd_name(std::uint16_t cmd) noexcept;

/// A packet header.
struct Header {
  std::uint16_t cmd = 0;
  std::uint16_t len = 0;
};

using Bytes = std::span<const std::uint8_t>;
using OutBytes = std::span<std::uint8_t>;

/// Reads the header and checks that len ≤ 256 and that the datagram holds exactly 4 + len bytes.
DecodeError decode_header(Bytes in, Header& out) noexcept;

// --- Encoding. Each returns the number of bytes written, or 0 when `out` is too small.

/// A packet with no payload (HOME, STATUS, DISABLE, ENABLE_FC, GET_DATA, DISCOVER, …).
std::size_t encode_empty(Cmd cmd, OutBytes out) noexcept;
/// DATA_FC with n = forces.size() ≤ 8 float32 (W5D: Fx, Fy, Fz in N, Tx, Ty, Tz in N·mm).
std::size_t encode_data_fc(std::span<const float> forces, OutBytes out) noexcept;
/// SET_FREQ, Hz.
std::size_t encode_set_freq(std::uint32_t hz, OutBytes out) noexcept;
std::size_t encode_data(const DataPayload& d, OutBytes out) noexcept;
std::size_t encode_status(const StatusPayload& s, OutBytes out) noexcept;
std::size_t encode_ack(AckCode code, OutBytes out) noexcept;
std::size_t encode_nack(NackCode code, OutBytes out) noexcept;

// --- Decoding with strict validation: the header (decode_header), then the command, then the
// exact payload size, then field values. On error `out` is left unspecified.

/// A packet of `cmd` with an empty payload.
DecodeError decode_empty(Bytes in, Cmd cmd) noexcept;
/// DATA_FC: len a multiple of 4 and ≤ 32; `out` receives the n floats, `n` their count.
DecodeError decode_data_fc(Bytes in, std::array<float, kMaxTaskForces>& out, std::size_t& n) noexcept;
DecodeError decode_set_freq(Bytes in, std::uint32_t& hz) noexcept;
DecodeError decode_data(Bytes in, DataPayload& out) noexcept;
DecodeError decode_status(Bytes in, StatusPayload& out) noexcept;
DecodeError decode_ack(Bytes in, AckCode& out) noexcept;
DecodeError decode_nack(Bytes in, NackCode& out) noexcept;

/// The NUL-padded text of a STATUS field, at most 32 characters, into `out` (NUL-terminated).
void status_text(const std::array<std::uint8_t, 32>& field, char (&out)[33]) noexcept;
/// Sets a STATUS text field (truncated to 32 bytes, NUL-padded).
void set_status_text(std::array<std::uint8_t, 32>& field, const char* text) noexcept;

}  // namespace sh::w5d
