# libFuzzer target of the replay reader. Needs clang: configure with CMAKE_CXX_COMPILER=clang++
# (scripts/fuzz-replay.sh does it in build/fuzz).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STEADYHAND_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
add_executable(fuzz_replay_reader fuzz_replay_reader.cpp)
target_link_libraries(fuzz_replay_reader PRIVATE steadyhand::replays steadyhand_flags)
target_compile_options(fuzz_replay_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_replay_reader PRIVATE -fsanitize=fuzzer,address,undefined)
