# The command-line program (and, later, the window and renderer).
file(GLOB STEADYHAND_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM STEADYHAND_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(steadyhand_app STATIC ${STEADYHAND_APP_SOURCES})
add_library(steadyhand::app ALIAS steadyhand_app)
target_include_directories(steadyhand_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(steadyhand_app PUBLIC STEADYHAND_VERSION="${PROJECT_VERSION}"
  PRIVATE STEADYHAND_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(steadyhand_app
  PUBLIC steadyhand::devices CLI11::CLI11
  PRIVATE steadyhand_flags nlohmann_json::nlohmann_json PkgConfig::SDL2 PkgConfig::SDL2_TTF PkgConfig::PNG)

add_executable(steadyhand src/main.cpp)
target_link_libraries(steadyhand PRIVATE steadyhand::app CLI11::CLI11 steadyhand_flags)
