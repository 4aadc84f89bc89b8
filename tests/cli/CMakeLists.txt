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
foreach(arm industrial_6dof redundant_7dof)
  dockplan_cli_test(ik_bench_${arm} ARGS ik-bench --model ${models}/${arm}.urdf --samples 100 --json
    PASS "\"success_rate_cold\": 1\\.0")
endforeach()
dockplan_cli_test(motion_industrial_6dof ARGS motion --model ${models}/industrial_6dof.urdf
  --from 0 0 0 0 0 0 --to 30 -20 40 10 -30 60 PASS "limits: ok")
dockplan_cli_test(motion_redundant_7dof ARGS motion --model ${models}/redundant_7dof.urdf
  --from 0 0 0 0 0 0 0 --to 30 -20 40 10 -30 60 15 PASS "limits: ok")
dockplan_cli_test(motion_rail_6dof ARGS motion --model ${models}/rail_6dof.urdf
  --from 0 0 0 0 0 0 --to 0.3 -20 40 10 -30 270 PASS "limits: ok")
