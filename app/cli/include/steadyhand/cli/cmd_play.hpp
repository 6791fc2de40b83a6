#pragma once
/// `steadyhand play`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_play.cpp), which returns the exit code.
#include "steadyhand/game/play.hpp"

#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand play`: the game. The options that override the settings file are empty (or false)
/// unless given.
struct PlayArgs {
  PlayOptions play;
  std::string settings;
  std::optional<std::string> size, device, w5d_address, record_dir;
  std::optional<int> samples, participant;
  std::optional<double> countdown_s, spin_us, volume;
  bool blind = false, no_record = false, no_fifo = false, no_sound = false;
  const CLI::App* command = nullptr;  ///< tells whether --pathway, --method, --seed were given
  void add_options(CLI::App& c);
};
int run(const PlayArgs& a);

}  // namespace sh
