# Replays one golden recording with the real binary: every recorded hash must match (exit 0) and
# the metrics must equal the expected ones byte for byte.
execute_process(COMMAND ${BIN} replay ${REPLAY} --json
  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "steadyhand replay ${REPLAY} exited ${rc}: ${err}\n${out}")
endif()
file(READ ${EXPECTED} expected)
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "metrics of ${REPLAY} differ from ${EXPECTED} (scripts/bless-replays.sh re-records the goldens "
                      "when the simulation changes on purpose)\n--- expected\n${expected}\n--- got\n${out}")
endif()
