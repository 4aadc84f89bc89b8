# The dockplan executable as a user runs it: outputs, exit codes and one-line errors.
set(models ${PROJECT_SOURCE_DIR}/models)

function(dockplan_cli_test name)
  cmake_parse_arguments(ARG "WILL_FAIL" "PASS;FAIL" "ARGS" ${ARGN})
  add_test(NAME cli.${name} COMMAND dockplan ${ARG_ARGS})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  if(ARG_PASS)
    set_tests_properties(cli.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${ARG_PASS}")
  endif()
  if(ARG_FAIL)
    set_tests_properties(cli.${name} PROPERTIES FAIL_REGULAR_EXPRESSION "${ARG_FAIL}")
  endif()
  if(ARG_WILL_FAIL)
    set_tests_properties(cli.${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endfunction()

dockplan_cli_test(usage WILL_FAIL ARGS)
dockplan_cli_test(model_json ARGS model ${models}/reference_5dof.urdf --json
  PASS "\"name\": \"wrist_roll\"")
dockplan_cli_test(model_reach ARGS model ${models}/reference_5dof.urdf
  PASS "reach: 1.000 m")
dockplan_cli_test(model_missing_file WILL_FAIL ARGS model ${models}/missing.urdf)
dockplan_cli_test(model_missing_file_message ARGS model ${models}/missing.urdf
  PASS "missing.urdf: no such file")
dockplan_cli_test(ik_stretched_arm ARGS ik --heading 180 --pitch 0 --offset 0 0.1 --json
  PASS "\"clearance_m\": 0\\.(4|39999)")
dockplan_cli_test(ik_out_of_reach ARGS ik --heading 180 --pitch 0 --offset 3 0 --json
  PASS "\"reason\": \"out of reach\"")
dockplan_cli_test(ik_vertical_pitch WILL_FAIL ARGS ik --heading 180 --pitch 90 --offset 0 0)
dockplan_cli_test(ik_vertical_pitch_message ARGS ik --heading 180 --pitch 90 --offset 0 0
  PASS "pitch_deg = 90")
dockplan_cli_test(ik_bench_keys ARGS ik-bench --samples 20 --json
  PASS "\"kdl_median_us\".*\"median_us_warm\".*\"success_rate_cold\"")
