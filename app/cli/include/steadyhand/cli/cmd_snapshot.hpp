#pragma once
/// `steadyhand snapshot`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_snapshot.cpp), which returns the exit code.
#include "steadyhand/engine/session_options.hpp"

#include <cstdint>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand snapshot`: one frame of a session, off-screen, to a PNG.
struct SnapshotArgs {
  SessionOptions session;
  std::uint64_t tick = 4000;  ///< 1 ms ticks stepped before the frame
  std::string size = "1280x720";
  std::string out;
  int samples = 4;
  void add_options(CLI::App& c);
};
int run(const SnapshotArgs& a);

}  // namespace sh
