# Google Benchmark targets: speed is measured here, never by a timed test.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE steadyhand::app benchmark::benchmark steadyhand_flags)
  target_compile_definitions(${name} PRIVATE STEADYHAND_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endforeach()
