# steadyhand_library(<name> [PUBLIC deps...] [PRIVATE deps...]): the library target
# steadyhand_<name> (alias steadyhand::<name>) of the folder it is called from, built from every
# source under src/, with the public headers of include/ and the project's flags. Every target
# is exported (cmake --install, find_package(steadyhand)) under its alias name.
function(steadyhand_library name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(steadyhand_${name} STATIC ${srcs})
  add_library(steadyhand::${name} ALIAS steadyhand_${name})
  set_target_properties(steadyhand_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(steadyhand_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(steadyhand_${name} ${ARGN} PRIVATE $<BUILD_INTERFACE:steadyhand_flags>)
  set_property(GLOBAL APPEND PROPERTY STEADYHAND_LIBRARIES steadyhand_${name})
  set_property(GLOBAL APPEND PROPERTY STEADYHAND_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()
