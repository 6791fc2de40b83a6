# Input sources (one file per device), the W5D client and emulator (w5d/), and the 1 kHz haptic
# thread (haptic/).
# SDL2 is PUBLIC: the public headers keep SDL types out (InputEvent, a forward-declared SDL_Event),
# but callers feed SDL events to the interactive devices and the tests build synthetic ones.
steadyhand_library(devices
  PUBLIC steadyhand::engine Threads::Threads PkgConfig::SDL2
  PRIVATE PkgConfig::SPNAV PkgConfig::TOMLPP)
# toml++ (population files): as in app/game, only this file needs the shared library's definitions.
set_source_files_properties(src/participant/population.cpp PROPERTIES COMPILE_DEFINITIONS "${STEADYHAND_TOML_DEFINITIONS}")
