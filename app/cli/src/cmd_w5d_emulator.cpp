// `steadyhand w5d-emulator`: a stand-in W5D on UDP (see devices/w5d_emulator.hpp).
#include "steadyhand/cli/cmd_w5d_emulator.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/devices/w5d/w5d_emulator.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>

namespace sh {
namespace {

std::atomic<bool> g_quit{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_quit_signal(int) { g_quit.store(true); }

}  // namespace

void W5dEmulatorArgs::add_options(CLI::App& c) {
  W5dEmulatorFaults& f = emu.faults;
  c.add_option("--bind", emu.bind_address, "Address to listen on (0.0.0.0 also hears discovery broadcasts)")
      ->capture_default_str();
  c.add_option("--port", emu.port, "UDP port (0: any free port, printed)")->capture_default_str();
  c.add_option("--seconds", seconds, "Stop after this many seconds (0: until a signal)")
      ->capture_default_str()
      ->check(real_range(0.0, INFINITY, false, false, "s"));
  c.add_option("--seed", emu.seed, "Seed of the random reply drops")->capture_default_str()->check(seed_range());
  c.add_option("--drop-every", f.drop_every, "Drop the reply to every Nth data request (0: never)");
  c.add_option("--drop-probability", f.drop_probability, "Drop each data reply with this probability, [0, 1]");
  c.add_option("--nack-every", f.nack_every, "NACK every Nth data request (0: never)");
  c.add_option("--late-us", f.late_us, "Delay replies by this many microseconds");
  c.add_option("--late-every", f.late_every, "Delay only every Nth reply (0: every reply when --late-us > 0)");
  c.add_option("--wrong-size-every", f.wrong_size_every, "Send a DATA reply 4 bytes short every Nth request");
  c.add_option("--home-failures", f.home_failures, "Fail the first K HOME requests");
  c.add_option("--home-ms", emu.home_duration_ms, "How long homing takes, ms")
      ->capture_default_str()
      ->check(real_range(0.0, 60000.0, false, false, "ms"));
  c.add_option("--fault-vector", f.fault_vector, "Report this fault vector (the device stays disabled)");
}

namespace {

void print_stats(const W5dEmulatorStats& s) {
  std::printf(
      "w5d-emulator: stopped%s: %llu requests (%llu DATA_FC), %llu replies, %llu dropped, "
      "%llu NACKed, %llu late, %llu malformed, %llu HOME\n",
      g_quit ? " on a signal" : "", static_cast<unsigned long long>(s.requests),
      static_cast<unsigned long long>(s.data_fc), static_cast<unsigned long long>(s.replies),
      static_cast<unsigned long long>(s.dropped), static_cast<unsigned long long>(s.nacked),
      static_cast<unsigned long long>(s.late), static_cast<unsigned long long>(s.malformed),
      static_cast<unsigned long long>(s.home_requests));
}

}  // namespace

int run(const W5dEmulatorArgs& a) {
  W5dEmulator emu(a.emu);
  const W5dEmulatorFaults& f = a.emu.faults;
  std::printf("w5d-emulator: listening on %s (serial %u)\n", emu.endpoint().to_string().c_str(), a.emu.serial);
  std::printf(
      "w5d-emulator: faults: drop every %u, drop probability %g, nack every %u, late %g us "
      "(every %u), wrong size every %u, home failures %u, fault vector 0x%08x\n",
      f.drop_every, f.drop_probability, f.nack_every, f.late_us, f.late_every, f.wrong_size_every, f.home_failures,
      f.fault_vector);
  if (a.seconds > 0)
    std::printf("w5d-emulator: serving for %g s\n", a.seconds);
  else
    std::printf("w5d-emulator: serving until Ctrl-C\n");
  std::fflush(stdout);
  g_quit = false;
  std::signal(SIGINT, on_quit_signal);
  std::signal(SIGTERM, on_quit_signal);
  emu.serve(g_quit, a.seconds);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  print_stats(emu.stats());
  return 0;
}

}  // namespace sh
