# Interoperability with another vendor's DDS: a client built against Eclipse Cyclone DDS (Debian's
# cyclonedds-dev, idlc from cyclonedds-tools; scripts/install-deps.sh installs both) from the
# DDS-level IDL the build ships (build/idl/dds), against a running `dockplan serve`.
find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the interoperability test is skipped")
  add_test(NAME cyclone_interop_test.skipped
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: Cyclone DDS not found (apt-get install cyclonedds-dev cyclonedds-tools, then reconfigure)")
  set_tests_properties(cyclone_interop_test.skipped PROPERTIES LABELS dds SKIP_REGULAR_EXPRESSION "SKIPPED")
  return()
endif()

# idlc output for the types the client uses (and the ones they include), generated at build time
# into the build tree, from the shipped IDL as a Cyclone user would.
set(cyclone_types
  builtin_interfaces/msg/Time std_msgs/msg/Header sensor_msgs/msg/JointState
  geometry_msgs/msg/Point geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose
  dockplan/msg/RequestId dockplan/msg/ApproachPathChoice
  dockplan/msg/PlanRequest dockplan/msg/PlanReply dockplan/msg/DockingStatus dockplan/msg/JointSetpoint)
set(cyclone_out ${CMAKE_CURRENT_BINARY_DIR}/idlc)
set(cyclone_sources)
foreach(type ${cyclone_types})
  get_filename_component(type_dir ${type} DIRECTORY)
  set(outputs ${cyclone_out}/${type}.c ${cyclone_out}/${type}.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_out}/${type_dir}
    COMMAND ${CYCLONE_IDLC} -x final -b ${DOCKPLAN_DDS_IDL_DIR} -o ${cyclone_out} -I ${DOCKPLAN_DDS_IDL_DIR}
            ${DOCKPLAN_DDS_IDL_DIR}/${type}.idl
    DEPENDS ${DOCKPLAN_DDS_IDL_FILES} dockplan_dds_idl
    COMMENT "idlc ${type}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${cyclone_out}/${type}.c)
endforeach()
# Generated code is not ours to warn about; the client is.
add_library(cyclone_dockplan_types STATIC ${cyclone_sources})
target_include_directories(cyclone_dockplan_types SYSTEM PUBLIC ${cyclone_out})
target_link_libraries(cyclone_dockplan_types PUBLIC CycloneDDS::ddsc)

add_executable(cyclone_client cyclone_client.c)
target_link_libraries(cyclone_client PRIVATE cyclone_dockplan_types m)
target_compile_definitions(cyclone_client PRIVATE _GNU_SOURCE)
dockplan_warnings(cyclone_client)

dockplan_test(cyclone_interop_test
  SOURCES cyclone_interop_test.cpp
  DEPENDS dockplan::transport nlohmann_json::nlohmann_json
  LABELS dds)
target_include_directories(cyclone_interop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/transport)
target_compile_definitions(cyclone_interop_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>"
                           CYCLONE_CLIENT="$<TARGET_FILE:cyclone_client>")
add_dependencies(cyclone_interop_test dockplan cyclone_client)
