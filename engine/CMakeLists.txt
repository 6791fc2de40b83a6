# The game's physics and rules: pathway, Bullet collision, metrics, the deterministic session step.
steadyhand_library(engine
  PUBLIC steadyhand::constraints steadyhand::base PkgConfig::BULLET
  PRIVATE PkgConfig::TOMLPP)
target_compile_definitions(steadyhand_engine PRIVATE STEADYHAND_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
# sqrt without errno: the per-tick centreline rebuild takes ~400 square roots, and with errno each
# is a scalar call guarded by a branch; without it they vectorise. IEEE sqrt is correctly rounded
# either way, so no result changes (this is not -ffast-math: no reassociation, no contraction).
target_compile_options(steadyhand_engine PRIVATE -fno-math-errno)
