#pragma once
/// `steadyhand run`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_run.cpp), which returns the exit code.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session_options.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand run`: one headless session driven by the kinematic path follower.
struct RunArgs {
  SessionOptions session;
  FollowerSettings follow;
  double duration = 60.0;  ///< simulated s
  bool json = false;
  void add_options(CLI::App& c);
};
int run(const RunArgs& a);

}  // namespace sh
