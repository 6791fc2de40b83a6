# Input sources and the 1 kHz haptic thread.
file(GLOB STEADYHAND_DEVICES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(STEADYHAND_DEVICES_SOURCES)
  add_library(steadyhand_devices STATIC ${STEADYHAND_DEVICES_SOURCES})
  target_include_directories(steadyhand_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # SDL2 is PUBLIC: the public headers keep SDL types out (InputEvent, a forward-declared SDL_Event),
  # but callers feed SDL events to the interactive devices and the tests build synthetic ones.
  target_link_libraries(steadyhand_devices PUBLIC steadyhand::engine Threads::Threads PkgConfig::SDL2
    PRIVATE steadyhand_flags PkgConfig::SPNAV)
else()
  add_library(steadyhand_devices INTERFACE)
  target_include_directories(steadyhand_devices INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(steadyhand_devices INTERFACE steadyhand::engine Threads::Threads)
endif()
add_library(steadyhand::devices ALIAS steadyhand_devices)
