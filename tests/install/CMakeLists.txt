# The installed package: cmake --install into a fresh prefix, then a CMake project of its own
# (consumer/) finds it with find_package(steadyhand), links steadyhand::engine and runs; and the
# installed binary runs on the installed assets.
add_test(NAME install.find_package_and_link
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(install.find_package_and_link PROPERTIES LABELS install TIMEOUT 300)
