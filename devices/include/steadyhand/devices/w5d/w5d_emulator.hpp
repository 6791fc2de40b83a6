#pragma once
/// A W5D emulator: answers the W5D UDP protocol (w5d_protocol.hpp) like the device, with a
/// simulated handle and run-time fault injection, so that the real client (w5d_client.hpp) can be
/// tested over real sockets and `steadyhand w5d-emulator` can stand in for the device.
///
/// The handle is the engine's simulated haptic handle (sim_handle.hpp): a mass-damper coupled to
/// a scripted hand motion, pushed by the last DATA_FC force, stepped at 1 kHz of wall-clock time.
/// State machine: disabled ⇄ force control (ENABLE_FC needs homed and no fault vector); DATA_FC
/// outside force control is refused with NACK "state change request". A fault vector disables
/// the device (like the firmware's safety monitor); clearing it leaves it disabled until ENABLE_FC.
/// The emulator is a test and bench tool, not a 1 kHz path: it locks a mutex and allocates freely.
#include "steadyhand/devices/w5d/protocol.hpp"
#include "steadyhand/devices/w5d/udp_socket.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/sim_handle.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace sh {

/// Faults to inject; "every N" counts DATA_FC/GET_DATA requests since the faults were set
/// (0: never). Set-up requests are only affected by the homing failures and the fault vector.
struct W5dEmulatorFaults {
  std::uint32_t nack_every = 0;        ///< NACK (state change request) every Nth data request
  std::uint32_t drop_every = 0;        ///< no reply to every Nth data request
  double drop_probability = 0.0;       ///< no reply with this probability (sh::Rng), [0, 1]
  std::uint32_t late_every = 0;        ///< delay every Nth reply by late_us (0 with late_us > 0: every reply)
  double late_us = 0.0;                ///< reply delay, µs
  std::uint32_t wrong_size_every = 0;  ///< a DATA reply 4 bytes short every Nth data request
  std::uint32_t wrong_cmd_every = 0;   ///< an ACK instead of DATA every Nth data request
  std::uint32_t home_failures = 0;     ///< the first K HOME requests fail
  bool home_failure_silent = false;    ///< a failed HOME gets no reply (else NACK state change)
  std::uint32_t fault_vector = 0;      ///< nonzero: the safety monitor tripped (device disabled)
};

struct W5dEmulatorConfig {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = w5d::kDevicePort;  ///< 0: an ephemeral port (tests)
  std::uint64_t seed = 1;                 ///< for drop_probability
  std::string device_type = "W5D";
  std::string device_name = "steadyhand W5D emulator";
  std::uint32_t serial = 5001;
  HandleSettings handle;             ///< the simulated handle (engine defaults)
  double hand_amplitude_mm = 15.0;   ///< scripted hand motion: a Lissajous figure, mm
  double hand_period_s = 1.5;        ///< its period, s
  double hand_tilt_rad = 0.2;        ///< its orientation wobble, rad
  double home_duration_ms = 0.0;     ///< how long a HOME takes, ms
  double force_watchdog_ms = 100.0;  ///< the force falls to zero without a DATA_FC for this long, ms
  W5dEmulatorFaults faults;
};

/// What the emulator saw and did.
struct W5dEmulatorStats {
  std::uint64_t requests = 0;       ///< datagrams received
  std::uint64_t data_requests = 0;  ///< DATA_FC and GET_DATA since the faults were last set
  std::uint64_t data_fc = 0;        ///< DATA_FC received in total
  std::uint64_t replies = 0;
  std::uint64_t dropped = 0;
  std::uint64_t nacked = 0;
  std::uint64_t late = 0;
  std::uint64_t malformed = 0;  ///< wrong-size or wrong-cmd replies injected
  std::uint64_t home_requests = 0;
  std::array<float, 6> last_force{};  ///< the last DATA_FC: Fx, Fy, Fz (N), Tx, Ty, Tz (N·mm)
  w5d::DataPayload last_data;         ///< the last DATA reply sent
  std::uint32_t state = 0;            ///< w5d::State
  std::uint32_t homed = 0;
  std::uint32_t faultvector = 0;
  std::uint32_t freq_hz = 1000;
};

class W5dEmulator {
 public:
  /// Binds the socket (InputError naming the address on failure); does not serve yet.
  explicit W5dEmulator(W5dEmulatorConfig config);
  ~W5dEmulator();
  W5dEmulator(const W5dEmulator&) = delete;
  W5dEmulator& operator=(const W5dEmulator&) = delete;

  /// The bound address (with the real port when port 0 was asked for).
  Ipv4Endpoint endpoint() const { return local_; }
  /// Serves on a thread of its own until stop().
  void start();
  /// Stops the thread (idempotent).
  void stop();
  /// Serves on the calling thread until `quit` becomes true or `seconds` (> 0) have passed.
  void serve(const std::atomic<bool>& quit, double seconds = 0.0);

  /// Replaces the injected faults (thread-safe); restarts the "every N" counters.
  void set_faults(const W5dEmulatorFaults& f);
  W5dEmulatorStats stats() const;

 private:
  struct Out {
    std::array<std::uint8_t, w5d::kMaxPacket> bytes{};
    std::size_t n = 0;  // 0: no reply
    double delay_us = 0.0;
  };
  void process(std::span<const std::uint8_t> in, Out& out);
  // process's handling of each command.
  static void nack(w5d::NackCode code, Out& out);
  void status_reply(Out& out);
  void home(Out& out);
  void disable(Out& out);
  void enable_force_control(Out& out);
  void set_freq(std::span<const std::uint8_t> in, Out& out);
  void data_fc(std::span<const std::uint8_t> in, Out& out);
  void data_reply(Out& out);
  void advance_handle(std::int64_t now_ns);
  void apply_fault_vector();

  W5dEmulatorConfig cfg_;
  UdpSocket sock_;
  Ipv4Endpoint local_;
  std::thread thread_;
  std::atomic<bool> quit_{false};

  mutable std::mutex mu_;  // guards everything below
  W5dEmulatorFaults faults_;
  W5dEmulatorStats stats_;
  Rng rng_;
  std::uint32_t home_failures_left_ = 0;
  HandleState handle_;
  Wrench force_;  // device frame
  std::int64_t force_time_ns_ = 0;
  std::int64_t sim_time_ns_ = 0;  // wall-clock time the handle has been stepped to
  std::int64_t t0_ns_ = 0;
  std::uint64_t sim_ticks_ = 0;
};

}  // namespace sh
