# The README is a guide, not a reference: at most MAX_LINES lines (the reference is in docs/).
# Run: cmake -DREADME=README.md -DMAX_LINES=300 -P readme_length.cmake
file(READ "${README}" text)
string(REGEX REPLACE "[^\n]" "" newlines "${text}")
string(LENGTH "${newlines}" lines)
if(NOT text MATCHES "\n$" AND NOT text STREQUAL "")
  math(EXPR lines "${lines} + 1")
endif()
if(lines GREATER MAX_LINES)
  message(FATAL_ERROR "${README}: ${lines} lines, more than ${MAX_LINES}: move reference material to docs/")
endif()
message(STATUS "${README}: ${lines} lines (at most ${MAX_LINES})")
