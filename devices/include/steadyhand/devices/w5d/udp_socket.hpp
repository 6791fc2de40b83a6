#pragma once
/// A small RAII IPv4 UDP socket for the W5D client and emulator. Set-up calls (open, bind,
/// connect, options) throw InputError naming the address and the errno text; the per-tick calls
/// (send, receive with a deadline) are noexcept, never allocate and report errors as values.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace sh {

/// An IPv4 address and port, both in host byte order.
struct Ipv4Endpoint {
  std::uint32_t addr = 0;  ///< e.g. 0x7F000001 for 127.0.0.1
  std::uint16_t port = 0;

  /// "127.0.0.1:55556".
  std::string to_string() const;
  /// Writes "a.b.c.d:port" into `out` (no allocation); returns `out`.
  const char* format(char (&out)[24]) const noexcept;
  bool operator==(const Ipv4Endpoint&) const = default;
};

/// Parses "a.b.c.d" or "a.b.c.d:port" (port 0 … 65535), with `default_port` when none is given.
/// InputError "<what> '<text>': <problem>" otherwise.
Ipv4Endpoint parse_ipv4_endpoint(const std::string& text, std::uint16_t default_port, const char* what);

/// Monotonic clock (CLOCK_MONOTONIC), ns.
std::int64_t monotonic_ns() noexcept;

/// Outcome of a per-tick socket call.
enum class UdpStatus : std::uint8_t {
  Ok = 0,
  Timeout,  ///< nothing arrived before the deadline (or, for try_receive, nothing queued)
  Refused,  ///< the peer's port is closed (ICMP port unreachable, connected sockets only)
  Error,    ///< another socket error (errno in UdpResult::err)
};

struct UdpResult {
  UdpStatus status = UdpStatus::Ok;
  std::size_t bytes = 0;  ///< datagram size (receive; truncated datagrams report their full size)
  int err = 0;            ///< errno on Error/Refused
  Ipv4Endpoint from;      ///< sender (receive)
};

class UdpSocket {
 public:
  /// Opens an IPv4 datagram socket (close-on-exec). InputError on failure.
  UdpSocket();
  ~UdpSocket();
  UdpSocket(UdpSocket&& o) noexcept;
  UdpSocket& operator=(UdpSocket&& o) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Binds to `at` (port 0: an ephemeral port). InputError "udp bind A:P: <errno text>".
  void bind(const Ipv4Endpoint& at);
  /// Binds to the first free port of [first_port, first_port + count); returns it. InputError
  /// when every port is taken.
  std::uint16_t bind_first_free(std::uint32_t addr, std::uint16_t first_port, int count);
  /// Allows sending to broadcast addresses (SO_BROADCAST).
  void set_broadcast(bool on);
  /// Lets several sockets bind the same address (SO_REUSEADDR), e.g. several listeners of one
  /// broadcast port.
  void set_reuse_address(bool on);
  /// Fixes the peer: send() goes there, only its datagrams are received, and ICMP errors are
  /// reported (UdpStatus::Refused).
  void connect(const Ipv4Endpoint& peer);
  /// The bound address and port.
  Ipv4Endpoint local() const;
  int fd() const noexcept { return fd_; }

  /// Sends one datagram to `to` (unconnected sockets).
  UdpResult send_to(std::span<const std::uint8_t> data, const Ipv4Endpoint& to) noexcept;
  /// Sends one datagram to the connected peer.
  UdpResult send(std::span<const std::uint8_t> data) noexcept;
  /// Receives one datagram into `buf`, waiting until `deadline_ns` (monotonic_ns()) at most.
  /// A datagram larger than `buf` is truncated and reported with its full size.
  UdpResult receive(std::span<std::uint8_t> buf, std::int64_t deadline_ns) noexcept;
  /// Receives one datagram if one is queued, without waiting.
  UdpResult try_receive(std::span<std::uint8_t> buf) noexcept;

 private:
  int fd_ = -1;
};

}  // namespace sh
