#pragma once
/// `steadyhand export`: its arguments (add_options() declares its command-line options) and
/// its run() (app/cli/src/cmd_export.cpp), which returns the exit code.
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace sh {

/// `steadyhand export`: a recording as per-tick columns, CSV and/or HDF5.
struct ExportArgs {
  std::string file;
  std::string csv;
  std::string hdf5;
  void add_options(CLI::App& c);
};
int run(const ExportArgs& a);

}  // namespace sh
