# Runs EXE with ARGS ("|"-separated, as add_test would split ";") and fails unless it exits with
# CODE. Its stdout and stderr are echoed, so PASS_REGULAR_EXPRESSION can check them as well.
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${EXE} ${args} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code STREQUAL "${CODE}")
  message(FATAL_ERROR "dockplan ${ARGS}: exit code ${code}, expected ${CODE}")
endif()
