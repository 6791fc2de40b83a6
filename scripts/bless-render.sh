#!/bin/sh
# Re-bless the renderer's reference images (tests/render/reference/*.png) after an intended change
# to how a scene looks: renders every reference scene off-screen (and the Xvfb window screenshot)
# and overwrites the PNGs. Look at them before committing.
#   scripts/bless-render.sh [BUILD_DIR]     (default build/x)
# The comparison (tests/render/render_support.hpp): a pixel differs when a channel is off by more
# than 12/255; at most 0.2 % of the pixels may differ.
set -eu
build=${1:-build/x}
cmake --build "$build" -j2 --target steadyhand_tests_render steadyhand
STEADYHAND_BLESS_RENDER=1 "$build/bin/steadyhand_tests_render" --gtest_filter='RenderReference.*:WindowUnderXvfb.*'
git status --short tests/render/reference
