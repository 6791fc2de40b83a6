# The include-direction check: every #include "steadyhand/<target>/..." in a library's sources and
# headers names the library itself or one it depends on, directly or through others, as CMake
# declares it (LAYOUT, written by steadyhand_write_layout in cmake/Library.cmake). Also:
# - each library depends only on libraries defined before it: the top-level add_subdirectory order
#   is the layering, so no dependency points upward and the graph has no cycle;
# - the architecture's rules below, which hold whatever a CMakeLists declares.
# Usage: cmake -DLAYOUT=<layout.cmake> -DROOT=<folder the messages are relative to> -P include_direction.cmake
cmake_minimum_required(VERSION 3.25)
if(NOT LAYOUT OR NOT ROOT)
  message(FATAL_ERROR "usage: cmake -DLAYOUT=<layout.cmake> -DROOT=<source folder> -P include_direction.cmake")
endif()
include(${LAYOUT})

# <library>|<a library or header prefix it never depends on nor includes>|<why>
set(rules
  "devices|replays|device code includes no file-format code"
  "render|devices|the renderer draws a Scene: it knows nothing of the devices"
  "render|engine/session|the renderer draws a Scene: it knows nothing of the session")

set(errors "")
function(fail msg)
  set(errors "${errors}  ${msg}\n" PARENT_SCOPE)
endfunction()

# The declared graph: definition order, and each library's transitive closure (reach_<lib>).
set(defined "")
foreach(lib IN LISTS STEADYHAND_LAYOUT_LIBRARIES)
  foreach(dep IN LISTS STEADYHAND_LAYOUT_DEPS_${lib})
    if(NOT dep IN_LIST defined)
      fail("${lib} depends on ${dep}, which is defined after it: an upward dependency or a cycle")
    endif()
  endforeach()
  list(APPEND defined ${lib})
  set(reach ${lib})
  set(todo ${STEADYHAND_LAYOUT_DEPS_${lib}})
  while(todo)
    list(POP_FRONT todo dep)
    if(NOT dep IN_LIST reach)
      list(APPEND reach ${dep})
      list(APPEND todo ${STEADYHAND_LAYOUT_DEPS_${dep}})
    endif()
  endwhile()
  set(reach_${lib} ${reach})
endforeach()

# The rules against the declared graph.
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" r "${rule}")
  list(GET r 0 lib)
  list(GET r 1 never)
  list(GET r 2 why)
  if(NOT never MATCHES "/" AND never IN_LIST reach_${lib})
    fail("${lib} depends on ${never}: ${why}")
  endif()
endforeach()

# Every include of every source and header.
set(n_files 0)
set(n_includes 0)
foreach(lib IN LISTS STEADYHAND_LAYOUT_LIBRARIES)
  set(dir ${STEADYHAND_LAYOUT_DIR_${lib}})
  file(GLOB_RECURSE files ${dir}/*.hpp ${dir}/*.h ${dir}/*.cpp ${dir}/*.c)
  set(others ${reach_${lib}})
  list(REMOVE_ITEM others ${lib})
  list(JOIN others ", " others)
  if(NOT others)
    set(others "nothing")
  endif()
  foreach(f IN LISTS files)
    math(EXPR n_files "${n_files} + 1")
    file(RELATIVE_PATH rel ${ROOT} ${f})
    file(STRINGS ${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]steadyhand/")
    foreach(line IN LISTS lines)
      math(EXPR n_includes "${n_includes} + 1")
      string(REGEX MATCH "steadyhand/([a-z0-9_]+)/([^\">]*)" m "${line}")
      set(target ${CMAKE_MATCH_1})
      set(header ${CMAKE_MATCH_1}/${CMAKE_MATCH_2})
      string(STRIP "${line}" line)
      if(NOT target IN_LIST STEADYHAND_LAYOUT_LIBRARIES)
        fail("${rel}: ${line}: there is no library '${target}'")
      elseif(NOT target IN_LIST reach_${lib})
        fail("${rel}: ${line}: ${lib} does not depend on ${target} (it depends on: ${others})")
      endif()
      foreach(rule IN LISTS rules)
        string(REPLACE "|" ";" r "${rule}")
        list(GET r 0 rule_lib)
        list(GET r 1 never)
        list(GET r 2 why)
        if(NOT never MATCHES "/")
          string(APPEND never "/")
        endif()
        string(FIND "${header}" "${never}" at)
        if(rule_lib STREQUAL lib AND at EQUAL 0)
          fail("${rel}: ${line}: ${why}")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

list(LENGTH STEADYHAND_LAYOUT_LIBRARIES n_libs)
if(n_includes EQUAL 0)
  fail("no steadyhand include found in ${n_files} files of ${n_libs} libraries: is LAYOUT right?")
endif()
if(errors)
  message(FATAL_ERROR "include direction: ${n_includes} includes in ${n_files} files of ${n_libs} libraries, "
                      "these break the declared dependencies (cmake/Library.cmake, each folder's CMakeLists.txt):\n"
                      "${errors}")
endif()
message(STATUS "include direction: ${n_includes} includes in ${n_files} files of ${n_libs} libraries follow the "
               "declared dependencies")
