#pragma once
/// `steadyhand replay`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_replay.cpp), which returns the exit code.
#include <cstdint>
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand replay`: re-simulate a recording, check its hashes, or run the counterfactual.
struct ReplayArgs {
  std::string file;
  bool json = false;
  std::optional<std::uint64_t> until;
  std::string method;
  std::string render_dir, size = "1280x720";
  double fps = 30.0;  ///< frames per second of simulated time
  /// --render: the first tick rendered; --window: the first tick shown.
  std::uint64_t from = 0;
  // --window: the viewer (app/game/replay_viewer.hpp).
  bool window = false, paused = false;
  double speed = 1.0;
  int ticks_per_frame = 0, samples = 0;
  long frames = 0;
  double seconds = 0.0;
  std::string screenshot, keys;
  void add_options(CLI::App& c);
};
int run(const ReplayArgs& a);

}  // namespace sh
