# The include-direction check can fail: run against fixture/ (a layout that breaks each rule once),
# it must exit non-zero and name every break, and only those.
# Usage: cmake -DCHECK=<include_direction.cmake> -DFIXTURE=<fixture folder> -P check_fixture.cmake
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${CMAKE_COMMAND} -DLAYOUT=${FIXTURE}/layout.cmake -DROOT=${FIXTURE} -P ${CHECK}
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
string(APPEND out "${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "the check passed a layout that breaks its rules:\n${out}")
endif()
set(expected
  "base depends on devices, which is defined after it"
  "engine/include/steadyhand/engine/upward.hpp: #include \"steadyhand/replays/format.hpp\": engine does not depend on replays"
  "devices/src/reads_replays.cpp: #include \"steadyhand/replays/reader.hpp\": devices does not depend on replays"
  "devices/src/reads_replays.cpp: #include \"steadyhand/replays/reader.hpp\": device code includes no file-format code"
  "render/src/draws_session.cpp: #include <steadyhand/engine/session.hpp>: the renderer draws a Scene: it knows nothing of the session"
  "replays/src/unknown.cpp: #include \"steadyhand/audio/buzzer.hpp\": there is no library 'audio'")
foreach(e IN LISTS expected)
  string(FIND "${out}" "${e}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the check did not report\n  ${e}\nIt said:\n${out}")
  endif()
endforeach()
# A device may include the engine it depends on.
string(FIND "${out}" "reads_replays.cpp: #include \"steadyhand/engine/session.hpp\"" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "the check reported an include the layout allows:\n${out}")
endif()
