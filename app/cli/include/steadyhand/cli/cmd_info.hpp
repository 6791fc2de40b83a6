#pragma once
/// `steadyhand info`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_info.cpp), which returns the exit code.
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand info`: what a replay file holds.
struct InfoArgs {
  std::string file;
  bool json = false;  ///< --json: one JSON object instead of the text
  void add_options(CLI::App& c);
};
int run(const InfoArgs& a);

}  // namespace sh
