# What every layer shares and that needs nothing but the standard library: the user-input error,
# whole-file reading and atomic writing, number formatting, the lock-free SPSC queue, the SIMD
# builds (simd_build.hpp) and the CPU check that picks one.
steadyhand_library(base)
target_compile_definitions(steadyhand_base PUBLIC STEADYHAND_VERSION="${PROJECT_VERSION}")
