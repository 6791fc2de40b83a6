#pragma once
/// `steadyhand trace`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_trace.cpp), which returns the exit code.
#include <optional>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand trace`: a constraint over a pose trajectory CSV (trace.hpp does the work).
struct TraceArgs {
  std::string method = "DFC6", params, input, output;
  std::optional<double> theta;
  void add_options(CLI::App& c);
};
int run(const TraceArgs& a);

}  // namespace sh
