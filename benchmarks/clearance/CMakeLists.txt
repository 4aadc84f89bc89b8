dockplan_benchmark(clearance_bench SOURCES clearance_bench.cpp DEPENDS dockplan::solver)
