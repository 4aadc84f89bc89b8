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

# dockplan_cli_exit(name CODE n ARGS ... [PASS re] [FAIL re]): the command exits with exactly n.
function(dockplan_cli_exit name)
  cmake_parse_arguments(ARG "" "CODE;PASS;FAIL" "ARGS" ${ARGN})
  string(REPLACE ";" "|" joined "${ARG_ARGS}")
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dockplan> -DCODE=${ARG_CODE} -DARGS=${joined}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/exit_code.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  if(ARG_PASS)
    set_tests_properties(cli.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${ARG_PASS}")
  endif()
  if(ARG_FAIL)
    set_tests_properties(cli.${name} PROPERTIES FAIL_REGULAR_EXPRESSION "${ARG_FAIL}")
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
# Every missing input file is worded the same way: "<path>: no such file".
dockplan_cli_test(analyze_missing_study ARGS analyze --study ${models}/studies/missing.yaml --out missing-out
  PASS "missing.yaml: no such file" FAIL "cannot open")
dockplan_cli_test(analyze_missing_model ARGS analyze --model ${models}/missing.urdf --out missing-out
  PASS "missing.urdf: no such file" FAIL "URDF file")
dockplan_cli_test(serve_missing_analysis ARGS serve --analysis ${models}/missing.json
  PASS "missing.json: no such file" FAIL "cannot be opened")
dockplan_cli_test(sim_sweep_missing_file ARGS sim-sweep ${models}/sweeps/missing.yaml
  PASS "missing.yaml: no such file" FAIL "cannot read")
dockplan_cli_test(sim_missing_scenario ARGS sim ${models}/scenarios/missing.yaml
  PASS "missing.yaml: no such file" FAIL "cannot open")

# A URDF cut short names the line and the element, not only TinyXML's "Error reading Attributes.".
file(READ ${models}/reference_5dof.urdf reference_urdf LIMIT 4230)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/truncated.urdf "${reference_urdf}")
dockplan_cli_exit(model_truncated_urdf CODE 1 ARGS model ${CMAKE_CURRENT_BINARY_DIR}/truncated.urdf
  PASS "truncated.urdf: malformed URDF: line [0-9]+, <[a-z_]+>: ")

# Errors in the flag's own name and unit (degrees unless --rad), joints counted from 1.
set(zero 0 0 0 0 0)
dockplan_cli_exit(motion_to_outside_limits CODE 1 ARGS motion --from ${zero} --to 200 0 0 0 0
  PASS "--to\\[1\\] \\(slew\\) = 200°, outside \\[-150°, 150°\\]")
dockplan_cli_exit(motion_from_outside_limits_rad CODE 1 ARGS motion --rad --from 0 2 0 0 0 --to ${zero}
  PASS "--from\\[2\\] \\(shoulder\\) = 2 rad, outside \\[-1.745 rad, 1.745 rad\\]")
dockplan_cli_exit(motion_v0_beyond_velocity CODE 1 ARGS motion --from ${zero} --to 10 0 0 0 0 --v0 100 0 0 0 0
  PASS "--v0\\[1\\] \\(slew\\) = 100°/s, outside \\[-45.8366°/s, 45.8366°/s\\]")
dockplan_cli_exit(motion_v0_cannot_brake CODE 1 ARGS motion --from 145 0 0 0 0 --to ${zero} --v0 45 0 0 0 0
  PASS "--v0\\[1\\] \\(slew\\) = 45°/s: braking at 114.592°/s² from --from\\[1\\] \\(slew\\) = 145° stops at 153.8")
dockplan_cli_exit(motion_jerk_not_positive CODE 1 ARGS motion --from ${zero} --to 10 0 0 0 0 --jerk 1000 0 1000 1000 1000
  PASS "--jerk\\[2\\] \\(shoulder\\) = 0°/s³: must be finite and > 0")
dockplan_cli_exit(motion_jerk_full_state CODE 1
  ARGS motion --from ${zero} --to 10 0 0 0 0 --jerk 1000 1000 1000 1000 1000 --formulation full-state
  PASS "--jerk needs --formulation condensed" FAIL "kCondensed")
dockplan_cli_exit(plan_pitch_outside CODE 1 ARGS plan --heading 180 --pitch 95
  PASS "--pitch = 95°, outside \\(-90°, 90°\\)" FAIL "pitch_rad")
dockplan_cli_exit(command_pitch_outside CODE 1 ARGS command start --heading 180 --pitch 95
  PASS "--pitch = 95°, outside \\(-90°, 90°\\)")

# Not an analysis.json: said in words, not as the JSON library's exception.
dockplan_cli_exit(serve_analysis_not_json CODE 1 ARGS serve --analysis ${models}/studies/quick.yaml
  PASS "quick.yaml: not JSON: .* at line 1, column [0-9]+; expected an analysis.json" FAIL "json.exception")

# No pose: which constraint bound the nearest attempt; exit code 3 (answered no).
dockplan_cli_exit(ik_not_found_says_why CODE 3 ARGS ik --heading 180 --pitch 0 --offset 0.7 0.7
  PASS "no docking pose: joint limits: no seed converged; the nearest attempt stops [0-9.]+ m from the path .* with shoulder at")
# (0.9, 0.9) passes beyond the sound reach bound: refused before any seed, saying so.
dockplan_cli_exit(ik_beyond_reach_says_why CODE 3 ARGS ik --heading 180 --pitch 0 --offset 0.9 0.9
  PASS "no docking pose: out of reach: the path passes farther from the first joint than any configuration reaches")
dockplan_cli_exit(ik_no_pose_exit_code CODE 3 ARGS ik --heading 180 --pitch 0 --offset 3 0)
dockplan_cli_test(ik_no_negative_zero ARGS ik --heading 180 --pitch 0 --offset 0 0.1
  PASS "1 docking pose:" FAIL "-0\\.0000")

# Usage errors exit 2 whatever CLI11's own code for them (105, 106, 109, 114).
dockplan_cli_exit(usage_no_command CODE 2 ARGS)
dockplan_cli_exit(usage_unknown_flag CODE 2 ARGS ik --heading 180 --pitch 0 --offset 0 0 --bogus)
dockplan_cli_exit(usage_missing_required CODE 2 ARGS ik --heading 180)
dockplan_cli_exit(usage_not_a_number CODE 2 ARGS ik --heading north --pitch 0 --offset 0 0)
dockplan_cli_exit(usage_not_a_choice CODE 2 ARGS ik --heading 180 --pitch 0 --offset 0 0 --mode sideways)
dockplan_cli_exit(usage_wrong_count CODE 2 ARGS ik --heading 180 --pitch 0 --offset 0)
dockplan_cli_exit(usage_extra_argument CODE 2 ARGS model ${models}/reference_5dof.urdf extra)
dockplan_cli_exit(help_exits_0 CODE 0 ARGS plan --help)

# Every subcommand's help documents the same exit codes; help text starts with a capital letter
# and shows no CLI11 default of a flag.
foreach(sub model ik ik-bench analyze motion motion-bench serve plan plan-bench command servo-bench
            vehicle bridge sim sim-sweep sim-montecarlo)
  dockplan_cli_test(help_exit_codes_${sub} ARGS ${sub} --help
    PASS "Exit codes \\(the same for every dockplan command\\):.*2  usage:.*3  answered no"
    FAIL "\\{false\\}|\\{true\\}|\n  -[-a-z, ]+[A-Z]*[ A-Z:]*  +[a-z]")
endforeach()
dockplan_cli_test(help_capitalised ARGS plan --help PASS "Approach heading, deg")

dockplan_cli_test(ik_stretched_arm ARGS ik --heading 180 --pitch 0 --offset 0 0.1 --json
  PASS "\"clearance_m\": 0\\.(4|39999)")
dockplan_cli_test(ik_out_of_reach ARGS ik --heading 180 --pitch 0 --offset 3 0 --json
  PASS "\"reason\": \"out of reach\"")
dockplan_cli_test(ik_vertical_pitch WILL_FAIL ARGS ik --heading 180 --pitch 90 --offset 0 0)
dockplan_cli_test(ik_vertical_pitch_message ARGS ik --heading 180 --pitch 90 --offset 0 0
  PASS "pitch_deg = 90")
dockplan_cli_test(ik_bench_keys ARGS ik-bench --samples 20 --json
  PASS "\"kdl_median_us\".*\"median_us_warm\".*\"success_rate_cold\"")

# A URDF as a vendor publishes it (tests/data/vendor): several leaves, limits only in a ROS 2
# MoveIt parameter file, meshes under a package folder, no link called base_link.
set(vendor ${PROJECT_SOURCE_DIR}/tests/data/vendor)
dockplan_cli_test(model_vendor_needs_tip ARGS model ${vendor}/vendor_6dof.urdf
  PASS "several leaf links.*--tip")
dockplan_cli_test(model_vendor_tip ARGS model ${vendor}/vendor_6dof.urdf --tip tcp --json
  PASS "\"tip\": \"tcp\"")
dockplan_cli_test(model_without_limits_file ARGS model ${PROJECT_SOURCE_DIR}/tests/data/bare_2dof.urdf
  PASS "no joint_limits.yaml beside it, so no acceleration limits")
dockplan_cli_test(motion_without_limits_file ARGS motion --model ${PROJECT_SOURCE_DIR}/tests/data/bare_2dof.urdf
  --from 0 0 --to 10 10 PASS "joint 'j1' has no acceleration limit, which joint motion")
dockplan_cli_test(ik_vendor_reference_link ARGS ik --model ${vendor}/vendor_6dof.urdf --tip tcp
  --package-path ${vendor}/packages --heading 180 --pitch 0 --offset 0 0.1
  PASS "reference link arm_base|reference link ds_body")
dockplan_cli_test(ik_vendor_mesh_warning ARGS ik --model ${vendor}/vendor_6dof.urdf --tip tcp
  --package-path ${vendor}/packages --heading 180 --pitch 0 --offset 0 0.1
  PASS "warning: link 'link3': mesh 'package://vendor_6dof_description/meshes/collision/forearm.stl' not found")
dockplan_cli_test(ik_unknown_reference_link ARGS ik --model ${vendor}/vendor_6dof.urdf --tip tcp
  --reference-link base_link --heading 180 --pitch 0 --offset 0 0.1 --no-collision
  PASS "--reference-link: link 'base_link' is not on the chain .*links fixed to its root: ds_body, arm_base")
dockplan_cli_test(analyze_reference_link_names_the_key ARGS analyze --model ${vendor}/vendor_6dof.urdf
  --tip tcp --study ${models}/studies/quick.yaml --no-cache --quiet
  --out ${CMAKE_CURRENT_BINARY_DIR}/vendor-quick PASS "study reference_link: 'base_link'.*set reference_link in the study")
dockplan_cli_test(analyze_tip_flag_and_study_differ ARGS analyze --model ${vendor}/vendor_6dof.urdf
  --tip tool0 --study ${vendor}/vendor_6dof.study.yaml --no-cache --quiet
  --out ${CMAKE_CURRENT_BINARY_DIR}/vendor-differ PASS "--tip tool0 and the study's tip_link 'tcp' differ")

# The shipped arms beside the reference arm: each loads and moves; the 6- and 7-joint ones solve
# random reachable targets cold.
foreach(arm industrial_6dof redundant_7dof rail_6dof)
  dockplan_cli_test(model_${arm} ARGS model ${models}/${arm}.urdf PASS "chain ds_body -> tcp")
endforeach()
foreach(arm industrial_6dof redundant_7dof rail_6dof)
  dockplan_cli_test(ik_bench_${arm} ARGS ik-bench --model ${models}/${arm}.urdf --samples 100 --json
    PASS "\"success_rate_cold\": 1\\.0")
endforeach()
dockplan_cli_test(motion_industrial_6dof ARGS motion --model ${models}/industrial_6dof.urdf
  --from 0 0 0 0 0 0 --to 30 -20 40 10 -30 60 PASS "limits: ok")
dockplan_cli_test(motion_redundant_7dof ARGS motion --model ${models}/redundant_7dof.urdf
  --from 0 0 0 0 0 0 0 --to 30 -20 40 10 -30 60 15 PASS "limits: ok")
# The yaw-pitch-pitch-roll arm in axis mode: it docks paths in its own plane and says so of others.
dockplan_cli_test(model_ypr_4dof ARGS model ${models}/ypr_4dof.urdf PASS "chain ds_body -> tcp")
dockplan_cli_test(ik_ypr_4dof_in_plane ARGS ik --model ${models}/ypr_4dof.urdf --mode axis
  --heading 210 --pitch 15 --offset 0 0.2 PASS "[12] docking poses?:")
dockplan_cli_exit(ik_ypr_4dof_out_of_plane CODE 3 ARGS ik --model ${models}/ypr_4dof.urdf --mode axis
  --heading 180 --pitch 0 --offset 0.1 0 PASS "out of the arm's plane: .* this path is 0.100 m from the nearest")
dockplan_cli_test(ik_bench_ypr_4dof ARGS ik-bench --model ${models}/ypr_4dof.urdf --mode axis --samples 100 --json
  PASS "\"success_rate_cold\": 1\\.0")
dockplan_cli_test(motion_ypr_4dof ARGS motion --model ${models}/ypr_4dof.urdf
  --from 0 0 0 0 --to 30 -20 40 120 PASS "limits: ok")
# The rail arm with collision checking: its in-plane paths have poses clear of the DS (the turret's
# fixed 5 mm gap to the DS is exempt in its SRDF), and the analysis says why the others have none.
dockplan_cli_test(ik_rail_6dof_in_plane_with_collision ARGS ik --model ${models}/rail_6dof.urdf
  --heading 180 --pitch 0 --offset 0 0.2 PASS "[0-9]+ docking poses?:")
dockplan_cli_test(analyze_rail_6dof_in_plane_paths ARGS analyze --model ${models}/rail_6dof.urdf
  --study ${PROJECT_SOURCE_DIR}/tests/data/small_collision.yaml --no-cache
  --out ${CMAKE_CURRENT_BINARY_DIR}/rail-small
  PASS "9 feasible, 0 guaranteed paths.*only the yaw joint turns: it docks only paths in such a plane, 9 of the 81")
# The shipped quick collision study: all 25 in-plane paths of each head-on direction, the lowest
# two (rail at its stop) too.
dockplan_cli_test(analyze_rail_6dof_quick_collision ARGS analyze --model ${models}/rail_6dof.urdf
  --study ${models}/studies/quick_collision.yaml --no-cache --quiet --threads 2
  --out ${CMAKE_CURRENT_BINARY_DIR}/rail-quick
  PASS "180 +0 +25 [^\n]*\n +180 +15 +25 ")
dockplan_cli_test(motion_rail_6dof ARGS motion --model ${models}/rail_6dof.urdf
  --from 0 0 0 0 0 0 --to 0.3 -20 40 10 -30 270 PASS "limits: ok")

# Load mode refuses a SCHED_FIFO priority out of range before it creates any participant.
dockplan_cli_exit(plan_bench_monitor_priority_out_of_range CODE 1
  ARGS plan-bench --clients 1 --seconds 1 --monitor-priority 120 --domain 150
  PASS "--monitor-priority = 120: must be in \\[0, 99\\]")
