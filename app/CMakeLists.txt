# The command-line program, the renderer and the game window.
enable_language(C)

# --- OpenGL loader -------------------------------------------------------------------------------
# glad 2 (Debian's python3-glad) generates an OpenGL 3.3 core loader in the build tree at build
# time; generated code is never committed. --reproducible: use the spec bundled with glad (no
# network).
find_program(GLAD_EXECUTABLE glad)
if(NOT GLAD_EXECUTABLE)
  message(FATAL_ERROR "glad not found: install the Debian package 'python3-glad' (or run scripts/install-deps.sh)")
endif()
set(STEADYHAND_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${STEADYHAND_GLAD_DIR}/src/gl.c ${STEADYHAND_GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --api gl:core=3.3 --out-path ${STEADYHAND_GLAD_DIR} --reproducible --quiet c
  COMMENT "Generating the OpenGL 3.3 core loader (glad)"
  VERBATIM)
# Generated C: not held to the project's warning flags.
add_library(steadyhand_glad STATIC ${STEADYHAND_GLAD_DIR}/src/gl.c)
set_target_properties(steadyhand_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(steadyhand_glad SYSTEM PUBLIC ${STEADYHAND_GLAD_DIR}/include)

# --- Renderer ------------------------------------------------------------------------------------
# Neither -lGL nor -lOSMesa is linked: both export the gl* symbols, and with both in one binary the
# direct calls were seen to bind to a no-op dispatch. Every GL function goes through glad, fed by
# SDL_GL_GetProcAddress (SDL dlopens libGL itself for the window) or by OSMesaGetProcAddress
# (libOSMesa is dlopen'ed RTLD_LOCAL at run time by the off-screen context, osmesa_context.cpp).
# SDL2, SDL2_ttf and libpng are found in cmake/Dependencies.cmake.
file(GLOB STEADYHAND_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp)
add_library(steadyhand_render STATIC ${STEADYHAND_RENDER_SOURCES})
add_library(steadyhand::render ALIAS steadyhand_render)
target_include_directories(steadyhand_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(steadyhand_render PRIVATE
  STEADYHAND_FONT_DIR="/usr/share/fonts/truetype/dejavu")
target_link_libraries(steadyhand_render
  PUBLIC steadyhand::devices PkgConfig::SDL2
  PRIVATE steadyhand_flags steadyhand_glad PkgConfig::SDL2_TTF PkgConfig::PNG ${CMAKE_DL_LIBS})

# --- Application ---------------------------------------------------------------------------------
file(GLOB STEADYHAND_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM STEADYHAND_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(steadyhand_app STATIC ${STEADYHAND_APP_SOURCES})
add_library(steadyhand::app ALIAS steadyhand_app)
target_include_directories(steadyhand_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(steadyhand_app PUBLIC STEADYHAND_VERSION="${PROJECT_VERSION}"
  PRIVATE STEADYHAND_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(steadyhand_app
  PUBLIC steadyhand::devices steadyhand::render CLI11::CLI11
  PRIVATE steadyhand_flags nlohmann_json::nlohmann_json PkgConfig::SDL2 PkgConfig::SDL2_TTF PkgConfig::PNG)

add_executable(steadyhand src/main.cpp)
target_link_libraries(steadyhand PRIVATE steadyhand::app CLI11::CLI11 steadyhand_flags)
