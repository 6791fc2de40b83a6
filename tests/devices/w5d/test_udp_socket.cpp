// The RAII UDP socket: address parsing, loopback send/receive, deadlines, errors.
#include "steadyhand/devices/w5d/udp_socket.hpp"

#include "steadyhand/base/errors.hpp"

#include <gtest/gtest.h>

#include <netinet/in.h>

namespace sh {
namespace {

TEST(Ipv4Endpoint, ParsesAddressesWithAndWithoutAPort) {
  EXPECT_EQ(parse_ipv4_endpoint("127.0.0.1", 55556, "x"), (Ipv4Endpoint{0x7F000001u, 55556}));
  EXPECT_EQ(parse_ipv4_endpoint("10.1.2.3:9", 55556, "x"), (Ipv4Endpoint{0x0A010203u, 9}));
  EXPECT_EQ(parse_ipv4_endpoint("127.0.0.1:55556", 0, "x").to_string(), "127.0.0.1:55556");
}

TEST(Ipv4Endpoint, RejectsMalformedAddressesNamingTheOption) {
  for (const char* s : {"", "a.b.c.d", "256.0.0.1", "1.2.3", "1.2.3.4:", "1.2.3.4:65536", "1.2.3.4:-1", ":80"}) {
    try {
      parse_ipv4_endpoint(s, 1, "--w5d-address");
      ADD_FAILURE() << s;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string("--w5d-address '") + s + "'", 0), 0u) << e.what();
    }
  }
}

TEST(UdpSocket, SendsAndReceivesOnLoopback) {
  UdpSocket a, b;
  a.bind({INADDR_LOOPBACK, 0});
  b.bind({INADDR_LOOPBACK, 0});
  const std::array<std::uint8_t, 3> msg{1, 2, 3};
  ASSERT_EQ(a.send_to(msg, b.local()).status, UdpStatus::Ok);
  std::array<std::uint8_t, 16> buf{};
  const UdpResult r = b.receive(buf, monotonic_ns() + 1'000'000'000);
  ASSERT_EQ(r.status, UdpStatus::Ok);
  EXPECT_EQ(r.bytes, 3u);
  EXPECT_EQ(r.from, a.local());
  EXPECT_EQ(buf[2], 3);
}

TEST(UdpSocket, ReceiveReturnsTimeoutAtTheDeadline) {
  UdpSocket a;
  a.bind({INADDR_LOOPBACK, 0});
  std::array<std::uint8_t, 16> buf{};
  const std::int64_t t0 = monotonic_ns();
  EXPECT_EQ(a.receive(buf, t0 + 2'000'000).status, UdpStatus::Timeout);
  EXPECT_GE(monotonic_ns() - t0, 2'000'000);
  EXPECT_EQ(a.try_receive(buf).status, UdpStatus::Timeout);
}

TEST(UdpSocket, OversizedDatagramsReportTheirFullSize) {
  UdpSocket a, b;
  a.bind({INADDR_LOOPBACK, 0});
  b.bind({INADDR_LOOPBACK, 0});
  std::array<std::uint8_t, 64> big{};
  a.send_to(big, b.local());
  std::array<std::uint8_t, 8> small{};
  const UdpResult r = b.receive(small, monotonic_ns() + 1'000'000'000);
  ASSERT_EQ(r.status, UdpStatus::Ok);
  EXPECT_EQ(r.bytes, 64u);
}

TEST(UdpSocket, AConnectedSocketSeesAClosedPortAsRefused) {
  Ipv4Endpoint gone;
  {
    UdpSocket tmp;
    tmp.bind({INADDR_LOOPBACK, 0});
    gone = tmp.local();
  }
  UdpSocket a;
  a.bind({INADDR_LOOPBACK, 0});
  a.connect(gone);
  const std::array<std::uint8_t, 1> msg{0};
  ASSERT_EQ(a.send(msg).status, UdpStatus::Ok);
  std::array<std::uint8_t, 8> buf{};
  EXPECT_EQ(a.receive(buf, monotonic_ns() + 500'000'000).status, UdpStatus::Refused);
}

TEST(UdpSocket, BindingATakenPortNamesTheAddress) {
  UdpSocket a;
  a.bind({INADDR_LOOPBACK, 0});
  UdpSocket b;
  try {
    b.bind(a.local());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(a.local().to_string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
  // bind_first_free moves on to the next port.
  UdpSocket c;
  const std::uint16_t p = c.bind_first_free(INADDR_LOOPBACK, a.local().port, 4);
  EXPECT_NE(p, a.local().port);
}

}  // namespace
}  // namespace sh
