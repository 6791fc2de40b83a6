# The layout: every #include "steadyhand/<target>/..." of every library follows the dependencies
# CMake declares (written at configure time by steadyhand_write_layout, cmake/Library.cmake), and
# the check itself fails on a layout that breaks its rules (fixture/).
add_test(NAME layout.include_direction
  COMMAND ${CMAKE_COMMAND} -DLAYOUT=${STEADYHAND_LAYOUT_FILE} -DROOT=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/include_direction.cmake)
add_test(NAME layout.include_direction_fails_on_a_bad_include
  COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/include_direction.cmake
    -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixture -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fixture.cmake)
set_tests_properties(layout.include_direction layout.include_direction_fails_on_a_bad_include PROPERTIES LABELS layout)

# Session::step is called in one file outside tests/ and bench/: the run loop. The libraries'
# archives and the Python module's objects are searched for calls (and the check fails on a
# second caller: session_step_callers_fixture). Run after the build, so it depends on nothing.
set(step_files "")
get_property(libs GLOBAL PROPERTY STEADYHAND_LIBRARIES)
foreach(t IN LISTS libs)
  list(APPEND step_files $<TARGET_FILE:${t}>)
endforeach()
if(TARGET steadyhand_python)
  list(APPEND step_files $<TARGET_OBJECTS:steadyhand_python>)
endif()
add_test(NAME layout.session_step_has_one_caller
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DFILES=${step_files}" -DALLOWED=run_loop.cpp.o
    -P ${CMAKE_CURRENT_SOURCE_DIR}/session_step_callers.cmake)
# The same check against the engine and the devices: the devices' haptic tick must not be let
# through, so allowing only another file must fail.
add_test(NAME layout.session_step_check_finds_a_second_caller
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DFILES=$<TARGET_FILE:steadyhand_engine>" -DALLOWED=session.cpp.o
    -P ${CMAKE_CURRENT_SOURCE_DIR}/session_step_callers.cmake)
set_tests_properties(layout.session_step_check_finds_a_second_caller PROPERTIES WILL_FAIL TRUE)
set_tests_properties(layout.session_step_has_one_caller layout.session_step_check_finds_a_second_caller
  PROPERTIES LABELS layout)
