#pragma once
/// `steadyhand bench-loop`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_bench_loop.cpp), which returns the exit code.
#include "steadyhand/engine/session_options.hpp"

#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand bench-loop`: the 1 kHz haptic thread timed against a device.
struct BenchLoopArgs {
  SessionOptions session;
  double seconds = 10.0;            ///< wall time, s
  std::string device = "follower";  ///< a device_names() name
  bool load = false;                ///< busy threads beside the haptic thread
  int load_threads = 0;             ///< 0: default_load_threads()
  double spin_us = 500.0;           ///< µs
  int priority = 80;
  bool no_fifo = false;
  bool no_mlock = false;
  int cpu = -1;
  std::string w5d_address;
  int participant = 0;
  std::string render;  ///< WIDTHxHEIGHT: render off-screen frames on the main thread; empty: none
  double render_fps = 60.0;
  void add_options(CLI::App& c);
};
int run(const BenchLoopArgs& a);

}  // namespace sh
