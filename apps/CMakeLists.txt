# The dockplan executable: main.cpp dispatches, each *_command.cpp is one subcommand.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dockplan ${app_sources})
target_link_libraries(dockplan PRIVATE dockplan::solver CLI11::CLI11 nlohmann_json::nlohmann_json)
dockplan_warnings(dockplan)
install(TARGETS dockplan RUNTIME DESTINATION bin)
