# The game's physics and rules: pathway, Bullet collision, metrics, the deterministic session step.
file(GLOB STEADYHAND_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(steadyhand_engine STATIC ${STEADYHAND_ENGINE_SOURCES})
add_library(steadyhand::engine ALIAS steadyhand_engine)
target_include_directories(steadyhand_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(steadyhand_engine
  PUBLIC steadyhand::constraints PkgConfig::BULLET
  PRIVATE steadyhand_flags PkgConfig::TOMLPP PkgConfig::ZSTD nlohmann_json::nlohmann_json Threads::Threads)
# sqrt without errno: the per-tick centreline rebuild takes ~400 square roots, and with errno each
# is a scalar call guarded by a branch; without it they vectorise. IEEE sqrt is correctly rounded
# either way, so no result changes (this is not -ffast-math: no reassociation, no contraction).
target_compile_options(steadyhand_engine PRIVATE -fno-math-errno)
