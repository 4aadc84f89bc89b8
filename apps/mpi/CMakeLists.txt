# dockplan-mpi: the MPI rank of `mpirun … dockplan sweep --mpi` (dockplan execs it). It links
# MPI and not Ipopt: Ipopt's sequential MUMPS exports MPI's C symbols as stubs, so the two cannot
# share a process. Each rank runs its analyses in a `dockplan sweep --worker` child.
add_executable(dockplan-mpi dockplan_mpi.cpp)
target_link_libraries(dockplan-mpi PRIVATE MPI::MPI_C CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
# Beside dockplan, where `dockplan sweep --mpi` looks for it.
set_target_properties(dockplan-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps)
dockplan_warnings(dockplan-mpi)
install(TARGETS dockplan-mpi RUNTIME DESTINATION bin)
