#pragma once
/// `steadyhand w5d-emulator`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_w5d_emulator.cpp), which returns the exit code.
#include "steadyhand/devices/w5d/w5d_emulator.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand w5d-emulator`: a stand-in W5D on UDP.
struct W5dEmulatorArgs {
  W5dEmulatorConfig emu;
  double seconds = 0.0;  ///< wall time, s; 0: until a signal
  void add_options(CLI::App& c);
};
int run(const W5dEmulatorArgs& a);

}  // namespace sh
