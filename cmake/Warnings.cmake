# Compiler flags every target of the project gets.
# -ffp-contract=off: no fused multiply-add contraction, so that replays are bit-exact on every
# build type and machine. -ffast-math is never used.
add_library(steadyhand_flags INTERFACE)
target_compile_options(steadyhand_flags INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
if(STEADYHAND_WERROR)
  target_compile_options(steadyhand_flags INTERFACE -Werror)
endif()
if(STEADYHAND_SANITIZE)
  target_compile_options(steadyhand_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(steadyhand_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# STEADYHAND_SCALAR_ONLY: no intrinsics compiled, every kernel in its Scalar build
# (base/include/steadyhand/base/simd_intrinsics.hpp).
if(STEADYHAND_SCALAR_ONLY)
  target_compile_definitions(steadyhand_flags INTERFACE STEADYHAND_SCALAR_ONLY=1)
endif()
