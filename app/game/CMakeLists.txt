# The game: the play loop in a window, its flow, settings, input map, sound, recording of every
# run, the headless demo, and the Scene built from a running session.
steadyhand_library(game
  PUBLIC steadyhand::render steadyhand::devices steadyhand::replays
  PRIVATE PkgConfig::SDL2 PkgConfig::TOMLPP)
# toml++ (the game's settings file): the engine links the library; only this file needs its
# definitions, so the other sources keep their flags.
set_source_files_properties(src/game_settings.cpp PROPERTIES COMPILE_DEFINITIONS "${STEADYHAND_TOML_DEFINITIONS}")
