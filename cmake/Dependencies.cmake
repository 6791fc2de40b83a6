# Every dependency comes from a Debian 12 package; nothing is vendored.
# A missing one stops the configure step with the name of the package that provides it.
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' (or run scripts/install-deps.sh)")
endif()

# Each module is also recorded (STEADYHAND_PKG_MODULES): the installed package's
# steadyhandConfig.cmake looks them up again for the exported targets that link them.
macro(steadyhand_require_pkg target module debpkg)
  pkg_check_modules(${target} QUIET IMPORTED_TARGET ${module})
  if(NOT ${target}_FOUND)
    message(FATAL_ERROR "pkg-config module '${module}' not found: install the Debian package '${debpkg}' (or run scripts/install-deps.sh)")
  endif()
  set_property(GLOBAL APPEND PROPERTY STEADYHAND_PKG_MODULES "${target}=${module}")
endmacro()

macro(steadyhand_require_cmake name debpkg)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "CMake package '${name}' not found: install the Debian package '${debpkg}' (or run scripts/install-deps.sh)")
  endif()
endmacro()

steadyhand_require_cmake(Eigen3 libeigen3-dev NO_MODULE)
# Debian's BulletConfig.cmake carries relative include paths; its pkg-config file is right.
# Double precision: every Bullet type is a double (BT_USE_DOUBLE_PRECISION comes with the cflags).
steadyhand_require_pkg(BULLET bullet-float64 libbullet-dev)
steadyhand_require_pkg(TOMLPP tomlplusplus libtomlplusplus-dev)
# Debian's toml++ is a shared library. A fuzzer sees no coverage inside it, so the fuzz build
# (STEADYHAND_FUZZ) compiles toml++ header-only into every file that parses TOML instead.
if(STEADYHAND_FUZZ)
  set(STEADYHAND_TOML_DEFINITIONS "TOML_HEADER_ONLY=1")
  set_target_properties(PkgConfig::TOMLPP PROPERTIES INTERFACE_COMPILE_OPTIONS "" INTERFACE_LINK_LIBRARIES ""
                                                     INTERFACE_LINK_OPTIONS "" INTERFACE_COMPILE_DEFINITIONS
                                                     "${STEADYHAND_TOML_DEFINITIONS}")
else()
  set(STEADYHAND_TOML_DEFINITIONS "TOML_HEADER_ONLY=0;TOML_SHARED_LIB=1")
endif()
steadyhand_require_pkg(ZSTD libzstd libzstd-dev)
steadyhand_require_cmake(CLI11 libcli11-dev CONFIG)
steadyhand_require_cmake(nlohmann_json nlohmann-json3-dev CONFIG)
steadyhand_require_cmake(Threads libc6-dev)
steadyhand_require_pkg(SDL2 sdl2 libsdl2-dev)
steadyhand_require_pkg(SDL2_TTF SDL2_ttf libsdl2-ttf-dev)
steadyhand_require_pkg(SPNAV spnav libspnav-dev)
steadyhand_require_pkg(PNG libpng libpng-dev)
# HDF5's C library (`export --hdf5`): Debian's serial one, by its pkg-config module (CMake's
# FindHDF5 would need the C language enabled for its test compile).
steadyhand_require_pkg(HDF5 hdf5 libhdf5-dev)

if(STEADYHAND_BUILD_TESTS)
  steadyhand_require_cmake(GTest libgtest-dev)
endif()
if(STEADYHAND_BUILD_BENCH)
  steadyhand_require_cmake(benchmark libbenchmark-dev)
endif()
