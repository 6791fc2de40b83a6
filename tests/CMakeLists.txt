# Tests mirror the source folders: tests/<library>/*.cpp links that library.
include(GoogleTest)

function(steadyhand_test_folder folder lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(exe steadyhand_tests_${folder})
  add_executable(${exe} ${srcs})
  target_link_libraries(${exe} PRIVATE ${lib} GTest::gtest GTest::gtest_main GTest::gmock steadyhand_flags ${ARGN})
  target_compile_definitions(${exe} PRIVATE
    STEADYHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEADYHAND_BINARY="$<TARGET_FILE:steadyhand>")
  add_dependencies(${exe} steadyhand)
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${folder})
endfunction()

steadyhand_test_folder(constraints steadyhand::constraints)
steadyhand_test_folder(engine steadyhand::engine)
steadyhand_test_folder(devices steadyhand::devices)
steadyhand_test_folder(app steadyhand::app)

# The bundled trajectory through the real binary gives the bundled expected output, bit for bit.
foreach(m UC DFC3T DFC3R FC6 DFC6)
  add_test(NAME trace.golden.${m}
    COMMAND ${CMAKE_COMMAND}
      -DBIN=$<TARGET_FILE:steadyhand> -DMETHOD=${m}
      -DINPUT=${PROJECT_SOURCE_DIR}/assets/trajectories/demo_poses.csv
      -DEXPECTED=${PROJECT_SOURCE_DIR}/assets/trajectories/demo_wrench_${m}.csv
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/trace_${m}.csv
      -P ${CMAKE_CURRENT_SOURCE_DIR}/app/trace_golden.cmake)
endforeach()
