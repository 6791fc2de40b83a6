# The paper's experiment with simulated participants, and its statistics; the protocol of an
# experiment with people and the order it draws. No SDL, no GL.
steadyhand_library(study
  PUBLIC steadyhand::devices steadyhand::replays
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TOMLPP)
# toml++ (the protocol file): as in app/game, only this file needs the shared library's definitions.
set_source_files_properties(src/protocol.cpp PROPERTIES COMPILE_DEFINITIONS "${STEADYHAND_TOML_DEFINITIONS}")
