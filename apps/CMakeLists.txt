# The dockplan executable: main.cpp dispatches, each *_command.cpp is one subcommand.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dockplan ${app_sources})
target_link_libraries(dockplan PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json orocos-kdl yaml-cpp)
foreach(module solver planner transport hardware)
  if(TARGET dockplan_${module})
    target_link_libraries(dockplan PRIVATE dockplan::${module})
  endif()
endforeach()
# Default model and studies are looked up in the source tree's models/ unless DOCKPLAN_MODELS_DIR
# (environment) names another folder.
target_compile_definitions(dockplan PRIVATE DOCKPLAN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# `dockplan sweep --mpi` execs dockplan-mpi beside it (built when MPI is found).
if(MPI_C_FOUND)
  add_subdirectory(mpi)
  add_dependencies(dockplan dockplan-mpi)
endif()
dockplan_warnings(dockplan)
install(TARGETS dockplan RUNTIME DESTINATION bin)
