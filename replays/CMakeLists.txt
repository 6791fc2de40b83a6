# The record/replay library: the file format (FORMAT.md), its writer, reader and re-simulating
# driver. golden/ holds the golden recordings the tests replay, expected/ their metrics.
steadyhand_library(replays
  PUBLIC steadyhand::engine
  PRIVATE PkgConfig::ZSTD nlohmann_json::nlohmann_json Threads::Threads)
