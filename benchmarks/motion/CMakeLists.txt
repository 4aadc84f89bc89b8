dockplan_benchmark(motion_bench SOURCES motion_bench.cpp DEPENDS dockplan::solver)
