dockplan_benchmark(kinematics_bench SOURCES kinematics_bench.cpp DEPENDS dockplan::solver Ceres::ceres)
