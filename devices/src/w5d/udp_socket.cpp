#include "steadyhand/devices/w5d/udp_socket.hpp"

#include "steadyhand/base/errors.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace sh {
namespace {

sockaddr_in to_sockaddr(const Ipv4Endpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.addr);
  a.sin_port = htons(e.port);
  return a;
}

std::string errno_text(int err) { return std::strerror(err); }

UdpResult from_errno(int err) noexcept {
  UdpResult r;
  r.err = err;
  r.status = (err == ECONNREFUSED)                   ? UdpStatus::Refused
             : (err == EAGAIN || err == EWOULDBLOCK) ? UdpStatus::Timeout
                                                     : UdpStatus::Error;
  return r;
}

}  // namespace

std::string Ipv4Endpoint::to_string() const {
  char b[24];
  return format(b);
}

const char* Ipv4Endpoint::format(char (&out)[24]) const noexcept {
  std::snprintf(out, sizeof out, "%u.%u.%u.%u:%u", (addr >> 24) & 0xFFu, (addr >> 16) & 0xFFu, (addr >> 8) & 0xFFu,
                addr & 0xFFu, static_cast<unsigned>(port));
  return out;
}

Ipv4Endpoint parse_ipv4_endpoint(const std::string& text, std::uint16_t default_port, const char* what) {
  const auto fail = [&](const char* problem) { return InputError(std::string(what) + " '" + text + "': " + problem); };
  std::string host = text;
  std::uint16_t port = default_port;
  if (const std::size_t colon = text.find(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string p = text.substr(colon + 1);
    if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos)
      throw fail("the port must be a number 0..65535");
    const unsigned long v = std::stoul(p);
    if (v > 65535) throw fail("the port must be a number 0..65535");
    port = static_cast<std::uint16_t>(v);
  }
  in_addr a{};
  if (host.empty() || inet_pton(AF_INET, host.c_str(), &a) != 1)
    throw fail("not an IPv4 address (expected a.b.c.d or a.b.c.d:port)");
  return Ipv4Endpoint{ntohl(a.s_addr), port};
}

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

UdpSocket::UdpSocket() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError("udp socket: " + errno_text(errno));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void UdpSocket::bind(const Ipv4Endpoint& at) {
  const sockaddr_in a = to_sockaddr(at);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw InputError("udp bind " + at.to_string() + ": " + errno_text(errno));
}

std::uint16_t UdpSocket::bind_first_free(std::uint32_t addr, std::uint16_t first_port, int count) {
  for (int i = 0; i < count && first_port + i <= 65535; ++i) {
    const sockaddr_in a = to_sockaddr({addr, static_cast<std::uint16_t>(first_port + i)});
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0)
      return static_cast<std::uint16_t>(first_port + i);
    if (errno != EADDRINUSE)
      throw InputError("udp bind " + Ipv4Endpoint{addr, static_cast<std::uint16_t>(first_port + i)}.to_string() + ": " +
                       errno_text(errno));
  }
  throw InputError("udp bind " + Ipv4Endpoint{addr, first_port}.to_string() + ": ports " + std::to_string(first_port) +
                   ".." + std::to_string(first_port + count - 1) + " are all in use");
}

void UdpSocket::set_broadcast(bool on) {
  const int v = on ? 1 : 0;
  if (::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &v, sizeof v) != 0)
    throw InputError("udp SO_BROADCAST: " + errno_text(errno));
}

void UdpSocket::set_reuse_address(bool on) {
  const int v = on ? 1 : 0;
  if (::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &v, sizeof v) != 0)
    throw InputError("udp SO_REUSEADDR: " + errno_text(errno));
}

void UdpSocket::connect(const Ipv4Endpoint& peer) {
  const sockaddr_in a = to_sockaddr(peer);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw InputError("udp connect " + peer.to_string() + ": " + errno_text(errno));
}

Ipv4Endpoint UdpSocket::local() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0)
    throw InputError(std::string("udp getsockname: ") + errno_text(errno));
  return Ipv4Endpoint{ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

UdpResult UdpSocket::send_to(std::span<const std::uint8_t> data, const Ipv4Endpoint& to) noexcept {
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n =
      ::sendto(fd_, data.data(), data.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  if (n < 0) return from_errno(errno);
  UdpResult r;
  r.bytes = static_cast<std::size_t>(n);
  return r;
}

UdpResult UdpSocket::send(std::span<const std::uint8_t> data) noexcept {
  const ssize_t n = ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
  if (n < 0) return from_errno(errno);
  UdpResult r;
  r.bytes = static_cast<std::size_t>(n);
  return r;
}

UdpResult UdpSocket::try_receive(std::span<std::uint8_t> buf) noexcept {
  sockaddr_in a{};
  socklen_t alen = sizeof a;
  // MSG_TRUNC: the return value is the datagram's real size, so an oversized packet is detected.
  const ssize_t n =
      ::recvfrom(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&a), &alen);
  if (n < 0) return from_errno(errno);
  UdpResult r;
  r.bytes = static_cast<std::size_t>(n);
  r.from = Ipv4Endpoint{ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
  return r;
}

UdpResult UdpSocket::receive(std::span<std::uint8_t> buf, std::int64_t deadline_ns) noexcept {
  for (;;) {
    UdpResult r = try_receive(buf);
    if (r.status != UdpStatus::Timeout) return r;
    const std::int64_t left = deadline_ns - monotonic_ns();
    if (left <= 0) return r;
    // ppoll, not poll: its timeout has nanosecond resolution (a tick budget is below 1 ms).
    pollfd p{fd_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    const int k = ::ppoll(&p, 1, &ts, nullptr);
    if (k < 0 && errno != EINTR) return from_errno(errno);
  }
}

}  // namespace sh
