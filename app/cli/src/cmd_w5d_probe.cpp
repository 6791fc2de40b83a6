// `steadyhand w5d-probe`: connect to a W5D (or the emulator), home it, and time the 1 kHz
// DATA_FC ↔ DATA exchange with zero force.
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/devices/w5d/w5d_device.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <time.h>
#include <vector>

namespace sh {

void add_w5d_probe_command(CLI::App& app, CommandList& out) {
  struct Opts {
    W5dConfig w5d;
    double seconds = 5.0;
    std::string roll_axis = "z";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "w5d-probe", "Connect to a W5D (discovery when no --w5d-address), home it, enable force control, run the "
                   "DATA_FC/DATA exchange at 1 kHz with zero force and print round-trip statistics.");
  c->add_option("--w5d-address", o->w5d.address, "Device address a.b.c.d[:port] (default: discover by broadcast)");
  c->add_option("--seconds", o->seconds, "How long to run the exchange, s")->capture_default_str();
  c->add_option("--budget-us", o->w5d.tick_budget_us, "Wait for each DATA reply this long, us")->capture_default_str();
  c->add_option("--host-port", o->w5d.host_port, "First host port tried (0: any free port)")->capture_default_str();
  c->add_option("--broadcast", o->w5d.broadcast_address, "Discovery broadcast address")->capture_default_str();
  c->add_option("--home-attempts", o->w5d.home_attempts, "HOME tries")->capture_default_str();
  c->add_option("--servo-hz", o->w5d.servo_hz, "Firmware servo rate to set, Hz")->capture_default_str();
  c->add_option("--w5d-roll-axis", o->roll_axis, "The handle's unactuated roll axis: x, y, z, -x, -y, -z")
      ->capture_default_str();
  out.push_back({c, [o] {
                   if (!(o->seconds > 0.0 && o->seconds <= 3600.0))
                     throw InputError("--seconds " + format_double(o->seconds) + ": must be in (0, 3600]");
                   W5dConfig cfg = o->w5d;
                   cfg.mount = w5d_mount_for_roll_axis(o->roll_axis);
                   cfg.log = [](const std::string& l) {
                     std::printf("w5d-probe: %s\n", l.c_str());
                     std::fflush(stdout);
                   };
                   W5dDevice dev(cfg);
                   const long long ticks = std::llround(o->seconds * 1000.0);
                   std::vector<double> rtt_us;
                   rtt_us.reserve(static_cast<std::size_t>(ticks));
                   double late_max_us = 0.0;
                   long long late_ticks = 0;
                   // Absolute 1 ms deadlines; after an overrun, skip to the next deadline (no burst).
                   timespec next{};
                   clock_gettime(CLOCK_MONOTONIC, &next);
                   const auto ns = [](const timespec& t) { return static_cast<long long>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec; };
                   for (long long i = 0; i < ticks; ++i) {
                     long long t = ns(next) + 1'000'000;
                     timespec now{};
                     clock_gettime(CLOCK_MONOTONIC, &now);
                     while (t < ns(now)) t += 1'000'000, ++late_ticks;
                     next.tv_sec = static_cast<time_t>(t / 1'000'000'000LL);
                     next.tv_nsec = static_cast<long>(t % 1'000'000'000LL);
                     clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
                     clock_gettime(CLOCK_MONOTONIC, &now);
                     late_max_us = std::max(late_max_us, static_cast<double>(ns(now) - t) / 1e3);
                     const DeviceSample s = dev.exchange(Wrench{});
                     if (s.fault == DeviceFault::None) rtt_us.push_back(static_cast<double>(dev.stats().last_rtt_ns) / 1e3);
                   }
                   dev.stop();
                   const W5dStats& st = dev.stats();
                   std::printf("w5d-probe: %llu exchanges, %llu good, %llu timeouts, %llu resyncs, %llu nacks, "
                               "%llu bad packets, %llu fault-vector, %llu not-ready, %llu disconnected, %llu stale drained\n",
                               static_cast<unsigned long long>(st.exchanges), static_cast<unsigned long long>(st.good),
                               static_cast<unsigned long long>(st.timeouts), static_cast<unsigned long long>(st.resyncs),
                               static_cast<unsigned long long>(st.nacks), static_cast<unsigned long long>(st.bad_packets),
                               static_cast<unsigned long long>(st.fault_vectors),
                               static_cast<unsigned long long>(st.not_ready),
                               static_cast<unsigned long long>(st.disconnected),
                               static_cast<unsigned long long>(st.stale_drained));
                   if (rtt_us.empty()) {
                     std::printf("w5d-probe: no good exchange\n");
                     return 1;
                   }
                   std::sort(rtt_us.begin(), rtt_us.end());
                   const auto q = [&](double p) {
                     return rtt_us[std::min(rtt_us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(rtt_us.size())))];
                   };
                   std::printf("w5d-probe: round trip median %.1f us, p99 %.1f us, max %.1f us (budget %.0f us)\n", q(0.5),
                               q(0.99), rtt_us.back(), cfg.tick_budget_us);
                   std::printf("w5d-probe: wake-up lateness max %.1f us, %lld deadlines skipped\n", late_max_us, late_ticks);
                   return 0;
                 }});
}

}  // namespace sh
