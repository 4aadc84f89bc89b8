# Design sweeps as users run them: one process, Slurm-array shards and mpirun give the same bytes.
# Labelled cli (it runs the dockplan executable): the sanitizer runs select their tests by label
# and do not build the executable.
find_program(DOCKPLAN_MPIRUN NAMES mpirun)
if(DOCKPLAN_MPIRUN AND MPI_C_FOUND)
  add_test(NAME sweep.same_bytes_every_way
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_identity.sh $<TARGET_FILE:dockplan> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep.same_bytes_every_way PROPERTIES LABELS cli TIMEOUT 300)
endif()
