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
