# Every external package comes from Debian 12 and is found here, once, as an imported target.
# Imported targets' include directories are SYSTEM, so -Werror applies to our code only.
find_package(PkgConfig REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(fcl REQUIRED)
# Collision meshes (STL, DAE, OBJ) for FCL BVH models.
find_package(assimp 5 REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(MPI COMPONENTS C)  # optional: `dockplan sweep --mpi` (OpenMPI from Debian)
find_package(orocos_kdl REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Threads REQUIRED)
# DDS-Security enclave checks (transport/src/participant_security.cpp): the OpenSSL Fast DDS uses.
find_package(OpenSSL 3 REQUIRED)
# Checked formatting (format strings checked at compile time) for messages and file text.
find_package(fmt 9 REQUIRED)

pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge)

# Ipopt's .pc file carries -std=c++11 in its Cflags, which would fight C++20: take only its include
# directories, definitions and libraries.
pkg_check_modules(IPOPT_PC REQUIRED ipopt)
if(NOT TARGET dockplan::ipopt)
  add_library(dockplan::ipopt INTERFACE IMPORTED)
  set_target_properties(dockplan::ipopt PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${IPOPT_PC_INCLUDE_DIRS}"
    INTERFACE_COMPILE_DEFINITIONS "HAVE_CSTDDEF"
    INTERFACE_LINK_LIBRARIES "${IPOPT_PC_LINK_LIBRARIES}")
endif()

if(DOCKPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  # Debian's librapidcheck-dev ships a CMake config (targets rapidcheck, rapidcheck_gtest) but no
  # version file: property tests of the docking controller.
  find_package(rapidcheck REQUIRED CONFIG)
endif()
if(DOCKPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
