# The paper's experiment with simulated participants, and its statistics. No SDL, no GL.
steadyhand_library(study
  PUBLIC steadyhand::devices steadyhand::replays
  PRIVATE nlohmann_json::nlohmann_json)
