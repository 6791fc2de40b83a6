#include "steadyhand/devices/w5d/w5d_emulator.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace sh {

using namespace w5d;

namespace {
constexpr std::int64_t kTickNs = 1'000'000;  // the emulated servo loop: 1 kHz
constexpr int kMaxCatchUpTicks = 50;         // after a stall, skip ahead instead of bursting
}  // namespace

W5dEmulator::W5dEmulator(W5dEmulatorConfig config) : cfg_(std::move(config)), rng_(cfg_.seed) {
  validate(cfg_.handle);
  if (!(cfg_.faults.drop_probability >= 0.0 && cfg_.faults.drop_probability <= 1.0))
    throw InputError("w5d emulator: the drop probability (--drop-probability) must be in [0, 1]");
  if (!(cfg_.faults.late_us >= 0.0 && cfg_.faults.late_us <= 10e6))
    throw InputError("w5d emulator: the lateness (--late-us) must be 0..10 s");
  const Ipv4Endpoint at = parse_ipv4_endpoint(cfg_.bind_address, cfg_.port, "w5d emulator bind address");
  sock_.bind(at);
  local_ = sock_.local();
  faults_ = cfg_.faults;
  home_failures_left_ = faults_.home_failures;
  stats_.state = static_cast<std::uint32_t>(State::Disabled);
  t0_ns_ = monotonic_ns();
  sim_time_ns_ = t0_ns_;
  apply_fault_vector();
  advance_handle(t0_ns_ + kTickNs);  // place the tool on the hand
}

W5dEmulator::~W5dEmulator() { stop(); }

void W5dEmulator::start() {
  if (thread_.joinable()) return;
  quit_ = false;
  thread_ = std::thread([this] { serve(quit_); });
}

void W5dEmulator::stop() {
  quit_ = true;
  if (thread_.joinable()) thread_.join();
}

void W5dEmulator::set_faults(const W5dEmulatorFaults& f) {
  std::lock_guard lock(mu_);
  faults_ = f;
  home_failures_left_ = f.home_failures;
  stats_.data_requests = 0;
  apply_fault_vector();
}

W5dEmulatorStats W5dEmulator::stats() const {
  std::lock_guard lock(mu_);
  return stats_;
}

void W5dEmulator::apply_fault_vector() {
  stats_.faultvector = faults_.fault_vector;
  if (faults_.fault_vector != 0) {
    stats_.state = static_cast<std::uint32_t>(State::Disabled);
    force_ = Wrench{};
  }
}

void W5dEmulator::advance_handle(std::int64_t now_ns) {
  int steps = 0;
  while (sim_time_ns_ + kTickNs <= now_ns) {
    if (++steps > kMaxCatchUpTicks) {
      sim_time_ns_ = now_ns;
      break;
    }
    sim_time_ns_ += kTickNs;
    ++sim_ticks_;
    // The watchdog: a device that stops hearing from its host stops pushing.
    if (sim_time_ns_ - force_time_ns_ > static_cast<std::int64_t>(cfg_.force_watchdog_ms * 1e6)) force_ = Wrench{};
    const double t = static_cast<double>(sim_ticks_) * 1e-3;
    const double w = 2.0 * std::numbers::pi / cfg_.hand_period_s;
    const double a = cfg_.hand_amplitude_mm;
    Pose hand;
    hand.p = Vec3(a * std::sin(w * t), 0.5 * a * std::sin(2.0 * w * t), 0.3 * a * std::sin(3.0 * w * t));
    hand.q = exp_map(cfg_.hand_tilt_rad * Vec3(std::sin(w * t), std::cos(0.7 * w * t), 0.5 * std::sin(0.3 * w * t)));
    const Wrench f = stats_.state == static_cast<std::uint32_t>(State::ForceControl) ? force_ : Wrench{};
    handle_step(cfg_.handle, handle_, hand, f, 1e-3);
  }
}

void W5dEmulator::data_reply(Out& out) {
  DataPayload d;
  const Pose& p = handle_.tool;
  const Eigen::Matrix3d m = p.q.normalized().toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    d.pos[static_cast<std::size_t>(i)] = static_cast<float>(p.p[i]);
    d.posdot[static_cast<std::size_t>(i)] = static_cast<float>(handle_.v[i]);
    d.omega[static_cast<std::size_t>(i)] = static_cast<float>(handle_.w[i]);
    for (int j = 0; j < 3; ++j) d.orr[static_cast<std::size_t>(3 * i + j)] = static_cast<float>(m(i, j));
  }
  const std::uint64_t k = stats_.data_requests;
  const auto every = [k](std::uint32_t n) { return n != 0 && k % n == 0; };
  if (every(faults_.nack_every)) {
    ++stats_.nacked;
    out.n = encode_nack(NackCode::StateChange, out.bytes);
    return;
  }
  if (every(faults_.wrong_size_every)) {
    // A consistent header that announces a payload 4 bytes short of DATA's.
    out.n = encode_data(d, out.bytes) - 4;
    out.bytes[2] = static_cast<std::uint8_t>(kDataPayloadSize - 4);
    ++stats_.malformed;
    return;
  }
  if (every(faults_.wrong_cmd_every)) {
    out.n = encode_ack(AckCode::StateChanged, out.bytes);
    ++stats_.malformed;
    return;
  }
  out.n = encode_data(d, out.bytes);
  stats_.last_data = d;
}

// A request's reply, by its command: each command's handling below. Requests without a payload
// must have length 0; SET_FREQ's and DATA_FC's decoders check theirs.
void W5dEmulator::process(std::span<const std::uint8_t> in, Out& out) {
  ++stats_.requests;
  Header h;
  const DecodeError he = decode_header(in, h);
  if (he == DecodeError::Truncated) return nack(NackCode::NullPacket, out);
  if (he != DecodeError::None) return nack(NackCode::LengthError, out);
  const bool empty = h.len == 0;
  switch (static_cast<Cmd>(h.cmd)) {
    case Cmd::Status:
      return empty ? status_reply(out) : nack(NackCode::LengthError, out);
    case Cmd::Home:
      return empty ? home(out) : nack(NackCode::LengthError, out);
    case Cmd::Disable:
      return empty ? disable(out) : nack(NackCode::LengthError, out);
    case Cmd::EnableFc:
      return empty ? enable_force_control(out) : nack(NackCode::LengthError, out);
    case Cmd::SetFreq:
      return set_freq(in, out);
    case Cmd::DataFc:
      return data_fc(in, out);
    case Cmd::GetData:
      if (!empty) return nack(NackCode::LengthError, out);
      ++stats_.data_requests;
      return data_reply(out);
    case Cmd::Discover:
      if (!empty) return nack(NackCode::LengthError, out);
      out.n = encode_empty(Cmd::DiscoverReply, out.bytes);
      return;
    case Cmd::DisplayEnc:
      return;  // no reply, as documented
    default:
      return nack(NackCode::UnknownPacket, out);  // torque control is not emulated
  }
}

void W5dEmulator::nack(NackCode code, Out& out) { out.n = encode_nack(code, out.bytes); }

void W5dEmulator::status_reply(Out& out) {
  StatusPayload s;
  set_status_text(s.device_type, cfg_.device_type.c_str());
  set_status_text(s.device_name, cfg_.device_name.c_str());
  s.serial_no = cfg_.serial;
  s.state = stats_.state;
  s.homed = stats_.homed;
  s.faultvector = stats_.faultvector;
  out.n = encode_status(s, out.bytes);
}

// HOME takes home_duration_ms; the first home_failures of them fail (silently, or with a NACK).
void W5dEmulator::home(Out& out) {
  ++stats_.home_requests;
  out.delay_us = cfg_.home_duration_ms * 1000.0;
  if (home_failures_left_ > 0) {
    --home_failures_left_;
    stats_.homed = 0;
    if (!faults_.home_failure_silent) nack(NackCode::StateChange, out);
    return;
  }
  stats_.homed = 1;
  out.n = encode_ack(AckCode::Homed, out.bytes);
}

void W5dEmulator::disable(Out& out) {
  stats_.state = static_cast<std::uint32_t>(State::Disabled);
  force_ = Wrench{};
  out.n = encode_ack(AckCode::StateChanged, out.bytes);
}

// Force control needs a homed device and no fault vector.
void W5dEmulator::enable_force_control(Out& out) {
  if (stats_.homed != 1 || stats_.faultvector != 0) return nack(NackCode::StateChange, out);
  stats_.state = static_cast<std::uint32_t>(State::ForceControl);
  force_ = Wrench{};
  out.n = encode_ack(AckCode::StateChanged, out.bytes);
}

void W5dEmulator::set_freq(std::span<const std::uint8_t> in, Out& out) {
  std::uint32_t hz = 0;
  if (decode_set_freq(in, hz) != DecodeError::None) return nack(NackCode::LengthError, out);
  if (hz < kMinFreqHz || hz > kMaxFreqHz) return nack(NackCode::StateChange, out);
  stats_.freq_hz = hz;
  out.n = encode_ack(AckCode::FreqChanged, out.bytes);
}

// DATA_FC: counted as a data request even when refused outside force control; a non-finite
// wrench pushes nothing. Answered with DATA.
void W5dEmulator::data_fc(std::span<const std::uint8_t> in, Out& out) {
  std::array<float, kMaxTaskForces> f{};
  std::size_t n = 0;
  if (decode_data_fc(in, f, n) != DecodeError::None) return nack(NackCode::LengthError, out);
  ++stats_.data_fc;
  ++stats_.data_requests;
  if (stats_.state != static_cast<std::uint32_t>(State::ForceControl)) return nack(NackCode::StateChange, out);
  for (std::size_t i = 0; i < 6; ++i) stats_.last_force[i] = f[i];
  Wrench w;
  w.force = Vec3(f[0], f[1], f[2]);
  w.torque = Vec3(f[3], f[4], f[5]);
  force_ = all_finite(w) ? w : Wrench{};
  force_time_ns_ = monotonic_ns();
  data_reply(out);
}

void W5dEmulator::serve(const std::atomic<bool>& quit, double seconds) {
  const std::int64_t end = seconds > 0.0 ? monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9) : INT64_MAX;
  std::array<std::uint8_t, kMaxPacket + 4> rx{};
  while (!quit.load(std::memory_order_relaxed)) {
    const std::int64_t now = monotonic_ns();
    if (now >= end) break;
    {
      std::lock_guard lock(mu_);
      advance_handle(now);
    }
    // Wake at least once per emulated servo tick, to step the handle.
    const UdpResult r = sock_.receive(rx, std::min(end, now + kTickNs));
    if (r.status != UdpStatus::Ok) continue;
    Out out;
    bool drop = false;
    {
      std::lock_guard lock(mu_);
      advance_handle(monotonic_ns());
      const std::uint64_t before = stats_.data_requests;
      process(std::span(rx.data(), std::min(r.bytes, rx.size())), out);
      if (stats_.data_requests != before && out.n != 0) {
        // Transport faults apply to the replies of data requests only.
        const std::uint64_t k = stats_.data_requests;
        const bool by_count = faults_.drop_every != 0 && k % faults_.drop_every == 0;
        const bool by_chance = faults_.drop_probability > 0.0 && rng_.uniform() < faults_.drop_probability;
        drop = by_count || by_chance;
        if (drop) ++stats_.dropped;
        if (!drop && faults_.late_us > 0.0 && (faults_.late_every == 0 || k % faults_.late_every == 0)) {
          out.delay_us = faults_.late_us;
          ++stats_.late;
        }
      }
      if (out.n != 0 && !drop) ++stats_.replies;
    }
    if (out.n == 0 || drop) continue;
    // Late replies hold up the requests queued behind them, as a busy device would (in order).
    if (out.delay_us > 0.0)
      std::this_thread::sleep_for(std::chrono::nanoseconds(static_cast<std::int64_t>(out.delay_us * 1e3)));
    (void)sock_.send_to(std::span(out.bytes.data(), out.n), r.from);
  }
}

}  // namespace sh
