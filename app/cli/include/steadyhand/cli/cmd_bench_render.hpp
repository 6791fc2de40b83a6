#pragma once
/// `steadyhand bench-render`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_bench_render.cpp), which returns the exit code.
#include "steadyhand/engine/session_options.hpp"

#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand bench-render`: the renderer's frame rate.
struct BenchRenderArgs {
  SessionOptions session;
  std::vector<std::string> sizes{"640x480", "1280x720"};
  int frames = 120;
  std::vector<int> samples{4, 1};
  bool window = false;
  bool phases = false;
  void add_options(CLI::App& c);
};
int run(const BenchRenderArgs& a);

}  // namespace sh
