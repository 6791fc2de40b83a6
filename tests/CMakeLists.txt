# Tests mirror the source folders: tests/<library>/*.cpp links that library.
include(GoogleTest)
set(STEADYHAND_TESTS_RUNNING_THE_BINARY render cli)

# The tree's and the program's paths, in one object file (support/paths.hpp says why).
add_library(steadyhand_test_paths STATIC support/paths.cpp)
target_include_directories(steadyhand_test_paths PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(steadyhand_test_paths PRIVATE steadyhand_flags)
target_compile_definitions(steadyhand_test_paths PRIVATE
  STEADYHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEADYHAND_BINARY="$<TARGET_FILE:steadyhand>")

function(steadyhand_test_folder folder lib)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(exe steadyhand_tests_${folder})
  add_executable(${exe} ${srcs} ${STEADYHAND_TEST_EXTRA_${folder}})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${lib} GTest::gtest GTest::gtest_main GTest::gmock steadyhand_flags
    steadyhand_test_paths ${ARGN})
  # Only the folders whose tests run the program need it built first (the tsan preset builds the
  # threaded folders without the program).
  if(folder IN_LIST STEADYHAND_TESTS_RUNNING_THE_BINARY)
    add_dependencies(${exe} steadyhand)
  endif()
  # STEADYHAND_TEST_FILTER_<folder>: tests left to an entry of their own (e.g. run under Xvfb).
  set(filter "")
  if(STEADYHAND_TEST_FILTER_${folder})
    set(filter TEST_FILTER ${STEADYHAND_TEST_FILTER_${folder}})
  endif()
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 ${filter} PROPERTIES LABELS ${folder})
endfunction()

# The allocation counter replaces the global operator new: one copy, in the binaries that count.
foreach(folder engine replays devices game)
  set(STEADYHAND_TEST_EXTRA_${folder} ${CMAKE_CURRENT_SOURCE_DIR}/support/alloc_counter.cpp)
endforeach()
steadyhand_test_folder(base steadyhand::base)
steadyhand_test_folder(constraints steadyhand::constraints)
steadyhand_test_folder(engine steadyhand::engine)
steadyhand_test_folder(replays steadyhand::replays)
steadyhand_test_folder(devices steadyhand::devices)
steadyhand_test_folder(render steadyhand::render)
set(STEADYHAND_TEST_FILTER_game "-ExperimentWindowUnderXvfb.*:ReplayViewerUnderXvfb.*")
steadyhand_test_folder(game steadyhand::game)
# The experiment's window and the replay viewer need a display: their tests in the game binary
# under xvfb-run (skipped, exit 77, where xvfb-run is not installed); they are left out of the
# folder's discovered tests.
# -noreset: the tests open one window after another, and a window opened while Xvfb resets
# (its last client gone) falls back to SDL's offscreen driver.
add_test(NAME game.experiment_window_xvfb
  COMMAND sh -c "command -v xvfb-run >/dev/null || exit 77; exec xvfb-run -a -s '-screen 0 1280x720x24 -noreset' \"$0\" --gtest_filter='ExperimentWindowUnderXvfb.*:ReplayViewerUnderXvfb.*'"
          $<TARGET_FILE:steadyhand_tests_game>)
set_tests_properties(game.experiment_window_xvfb PROPERTIES
  LABELS game SKIP_RETURN_CODE 77 ENVIRONMENT STEADYHAND_REQUIRE_DISPLAY=1)
steadyhand_test_folder(study steadyhand::study nlohmann_json::nlohmann_json)
steadyhand_test_folder(sweep steadyhand::sweep nlohmann_json::nlohmann_json)
# The kill-anywhere test of the experiment (about half a minute) has an entry of its own, so that
# it can be run alone: ctest -L kill_anywhere.
set(STEADYHAND_TEST_FILTER_cli "-ExperimentKillAnywhere.*")
steadyhand_test_folder(cli steadyhand::cli nlohmann_json::nlohmann_json)
add_test(NAME cli.kill_anywhere COMMAND steadyhand_tests_cli --gtest_filter=ExperimentKillAnywhere.*)
set_tests_properties(cli.kill_anywhere PROPERTIES LABELS "cli;kill_anywhere" TIMEOUT 300)

# The bundled trajectory through the real binary gives the bundled expected output, bit for bit
# (DFC6C, the coupled method, has no independent Python reference: only this pin).
foreach(m UC DFC3T DFC3R FC6 DFC6 DFC6C)
  add_test(NAME trace.golden.${m}
    COMMAND ${CMAKE_COMMAND}
      -DBIN=$<TARGET_FILE:steadyhand> -DMETHOD=${m}
      -DINPUT=${PROJECT_SOURCE_DIR}/assets/trajectories/demo_poses.csv
      -DEXPECTED=${PROJECT_SOURCE_DIR}/assets/trajectories/demo_wrench_${m}.csv
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/trace_${m}.csv
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/trace_golden.cmake)
endforeach()

# Independent Python reference (tests/constraints/reference_dfc.py, written from dfc-conventions.md
# alone) against `steadyhand trace`: the bundled demo outputs, and a fresh random trajectory run
# through the real binary.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(ref ${PROJECT_SOURCE_DIR}/tests/constraints/reference_dfc.py)
  set(traj ${PROJECT_SOURCE_DIR}/assets/trajectories)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/reference_dfc)
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME reference_dfc.make_random
    COMMAND ${Python3_EXECUTABLE} ${ref} --make-random 5000 12345 ${dir}/poses.csv)
  set_tests_properties(reference_dfc.make_random PROPERTIES FIXTURES_SETUP ref_poses LABELS constraints)
  foreach(m UC DFC3T DFC3R FC6 DFC6)
    add_test(NAME reference_dfc.demo.${m}
      COMMAND ${Python3_EXECUTABLE} ${ref} --method ${m} --input ${traj}/demo_poses.csv
              --compare ${traj}/demo_wrench_${m}.csv)
    set_tests_properties(reference_dfc.demo.${m} PROPERTIES LABELS constraints)
    add_test(NAME reference_dfc.trace.${m}
      COMMAND $<TARGET_FILE:steadyhand> trace --method ${m} --input ${dir}/poses.csv --output ${dir}/wrench_${m}.csv)
    set_tests_properties(reference_dfc.trace.${m} PROPERTIES FIXTURES_REQUIRED ref_poses FIXTURES_SETUP ref_wrench_${m})
    add_test(NAME reference_dfc.random.${m}
      COMMAND ${Python3_EXECUTABLE} ${ref} --method ${m} --input ${dir}/poses.csv --compare ${dir}/wrench_${m}.csv)
    set_tests_properties(reference_dfc.random.${m} PROPERTIES
      FIXTURES_REQUIRED "ref_poses;ref_wrench_${m}" LABELS constraints)
  endforeach()
  # The report's statistics (summary.json of a small study) against scipy's and statsmodels', to 4
  # significant digits, under the Python the module is tested with (the system's, where apt puts
  # them); skipped (exit 77) where those packages are not installed.
  set(stats_python ${Python3_EXECUTABLE})
  if(Python_EXECUTABLE)
    set(stats_python ${Python_EXECUTABLE})
  endif()
  add_test(NAME study.report_statistics_match_scipy
    COMMAND ${stats_python} ${PROJECT_SOURCE_DIR}/tests/study/check_report_statistics.py
            --run $<TARGET_FILE:steadyhand>)
  set_tests_properties(study.report_statistics_match_scipy PROPERTIES LABELS study SKIP_RETURN_CODE 77)
  # `info --json` against `info`'s text form: every field printed, the same values, exit code and error.
  add_test(NAME cli.info_json_matches_the_text
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_info_json.py $<TARGET_FILE:steadyhand>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/info_json)
  set_tests_properties(cli.info_json_matches_the_text PROPERTIES LABELS cli)
  if(STEADYHAND_PYTHON)
    # With the module built, its statistics must also be the report's, bit for bit.
    set_tests_properties(study.report_statistics_match_scipy PROPERTIES
      ENVIRONMENT "PYTHONPATH=${STEADYHAND_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
else()
  message(WARNING "python3 not found: the independent reference checks of the constraint and the report are skipped")
endif()

# Golden replays: each recording in replays/golden/ re-simulated by the real binary must match every
# recorded state hash and give exactly the expected metrics (scripts/bless-replays.sh re-records).
file(GLOB golden_replays CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/replays/golden/*.shreplay)
foreach(g ${golden_replays})
  get_filename_component(name ${g} NAME_WE)
  add_test(NAME replay.golden.${name}
    COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:steadyhand> -DREPLAY=${g}
      -DEXPECTED=${PROJECT_SOURCE_DIR}/replays/expected/${name}.json
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_golden.cmake)
  set_tests_properties(replay.golden.${name} PROPERTIES LABELS replays)
endforeach()

# The libFuzzer target of the replay reader: only in a clang build configured with
# -DSTEADYHAND_FUZZ=ON (scripts/fuzz.sh does that in its own build folder).
option(STEADYHAND_FUZZ "Build the libFuzzer target of the replay reader (clang only)" OFF)
if(STEADYHAND_FUZZ)
  add_subdirectory(fuzz)
endif()

# The include direction of every library (layout/) and the installed package (install/).
add_subdirectory(layout)
add_subdirectory(install)

# Sweeps past one machine: a Slurm cluster of its own (slurm/), Dask (dask/), the .deb and .tar.gz
# of CPack (packaging/). The Slurm and Dask runs of the small plan are compared byte for byte with
# its local run, sweep.local_reference (sweep --jobs 2, then sweep-report), on support/sweep-small.toml.
if(DEFINED Python_EXECUTABLE)
  set(STEADYHAND_TEST_PYTHON ${Python_EXECUTABLE})
else()
  set(STEADYHAND_TEST_PYTHON /usr/bin/python3)
endif()
set(STEADYHAND_SWEEP_TEST_PLAN ${CMAKE_CURRENT_SOURCE_DIR}/support/sweep-small.toml)
set(STEADYHAND_SWEEP_REFERENCE ${CMAKE_CURRENT_BINARY_DIR}/sweep-reference/report)
add_test(NAME sweep.local_reference
  COMMAND sh -c "rm -rf \"$1\" && \"$0\" sweep \"$2\" --out \"$1/sweep\" --jobs 2 && \"$0\" sweep-report \"$1/sweep\" --out \"$1/report\""
    $<TARGET_FILE:steadyhand> ${CMAKE_CURRENT_BINARY_DIR}/sweep-reference ${STEADYHAND_SWEEP_TEST_PLAN})
set_tests_properties(sweep.local_reference PROPERTIES FIXTURES_SETUP sweep_reference LABELS "slurm;dask")
add_subdirectory(slurm)
if(STEADYHAND_PYTHON)
  add_subdirectory(packaging)
  add_subdirectory(dask)
endif()

# The Python module (python/): each tests/python/test_*.py under /usr/bin/python3 -m pytest, with
# the built package on PYTHONPATH and the steadyhand binary to compare with.
if(STEADYHAND_PYTHON)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${STEADYHAND_PYTHON_DIR};STEADYHAND_BIN=$<TARGET_FILE:steadyhand>;STEADYHAND_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The documentation (tests/docs/): docs/commands.md against `steadyhand --help`, every subcommand
# and option both ways, and the examples of the other pages against it too; every relative link
# resolves; the README stays a guide of at most 300 lines.
file(GLOB doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.commands
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_commands.py $<TARGET_FILE:steadyhand>
            ${PROJECT_SOURCE_DIR}/docs/commands.md ${PROJECT_SOURCE_DIR}/README.md ${doc_pages})
  add_test(NAME docs.links
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
            ${PROJECT_SOURCE_DIR}/README.md ${doc_pages} ${PROJECT_SOURCE_DIR}/replays/FORMAT.md)
  set_tests_properties(docs.commands docs.links PROPERTIES LABELS docs)
endif()
add_test(NAME docs.readme_length
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DMAX_LINES=300
          -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_length.cmake)
set_tests_properties(docs.readme_length PROPERTIES LABELS docs)
