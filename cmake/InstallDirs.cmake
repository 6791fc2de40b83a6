# Where cmake --install puts the assets (relative to the prefix), and the same as seen from the
# installed binary's folder, so that an installed tree can be moved (engine/src/assets.cpp).
set(STEADYHAND_INSTALL_ASSETS_DIR ${CMAKE_INSTALL_DATADIR}/steadyhand/assets)
set(STEADYHAND_INSTALL_FULL_ASSETS_DIR ${CMAKE_INSTALL_FULL_DATADIR}/steadyhand/assets)
file(RELATIVE_PATH STEADYHAND_ASSETS_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR} ${STEADYHAND_INSTALL_FULL_ASSETS_DIR})
# Where the package's CMake files go: <prefix>/lib/cmake/steadyhand, searched by find_package.
set(STEADYHAND_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/steadyhand)
