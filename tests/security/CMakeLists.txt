# DDS-Security: scripts/make-security.sh (openssl at test time), the enclave checks, a secured
# `dockplan serve` and `dockplan plan`, and participants without the right credentials.
dockplan_test(security_test
  SOURCES security_test.cpp
  DEPENDS dockplan::transport dockplan::hardware nlohmann_json::nlohmann_json
  LABELS dds)
target_include_directories(security_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/transport)
target_compile_definitions(security_test PRIVATE DOCKPLAN_EXECUTABLE="$<TARGET_FILE:dockplan>")
add_dependencies(security_test dockplan)
