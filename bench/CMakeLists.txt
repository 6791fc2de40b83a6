# Google Benchmark targets: speed is measured here, never by a timed test. Each links only the
# library it measures.
function(steadyhand_bench name lib)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${lib} benchmark::benchmark steadyhand_flags)
  target_compile_definitions(${name} PRIVATE STEADYHAND_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endfunction()
steadyhand_bench(bench_constraints steadyhand::constraints)
steadyhand_bench(bench_closest_point steadyhand::engine)
steadyhand_bench(bench_collision steadyhand::engine)
steadyhand_bench(bench_session steadyhand::engine)
steadyhand_bench(bench_replay steadyhand::replays)
steadyhand_bench(bench_buzz_synth steadyhand::game)
