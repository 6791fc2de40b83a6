# Installs the build (BUILD_DIR) into WORK/prefix, configures, builds and runs the consumer project
# against it, then runs the installed binary.
cmake_minimum_required(VERSION 3.25)
set(prefix ${WORK}/prefix)
set(consumer_build ${WORK}/consumer)
file(REMOVE_RECURSE ${WORK})

function(run what)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/steadyhand share/steadyhand/assets/pathways/01.toml include/steadyhand/engine/session.hpp
          lib/cmake/steadyhand/steadyhandConfig.cmake lib/cmake/steadyhand/steadyhandTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f} into ${prefix}")
  endif()
endforeach()

set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${consumer_build} -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} ${launcher} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run("building the consumer" ${CMAKE_COMMAND} --build ${consumer_build})
run("running the consumer" ${consumer_build}/consumer)
message(STATUS "consumer: ${out}")

# The installed binary finds the installed assets beside it (bin/../share/steadyhand/assets)
# before the source tree's: it runs, and without the installed pathway 1 it names that file.
run("the installed binary" ${prefix}/bin/steadyhand run --duration 0.05)
file(REMOVE ${prefix}/share/steadyhand/assets/pathways/01.toml)
execute_process(COMMAND ${prefix}/bin/steadyhand run --duration 0.05 --pathway 1
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
string(FIND "${out}${err}" "${prefix}/share/steadyhand/assets/pathways/01.toml" at)
if(rc EQUAL 0 OR at EQUAL -1)
  message(FATAL_ERROR "the installed binary did not read the installed assets (exit ${rc}):\n${out}\n${err}")
endif()
