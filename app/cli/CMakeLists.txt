# The `steadyhand` command line: main, the command table, one file per command.
steadyhand_library(cli
  PUBLIC steadyhand::game steadyhand::study steadyhand::sweep CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::SDL2 PkgConfig::HDF5)
add_executable(steadyhand main.cpp)
target_link_libraries(steadyhand PRIVATE steadyhand::cli steadyhand_flags)
