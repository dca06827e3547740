# Benchmarks (Google Benchmark): speed targets are measured here, never asserted in tests.
# Run: build/release/tests/bench/bench_core --benchmark_min_time=0.5
find_package(benchmark REQUIRED)

add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE mavrisk_analysis benchmark::benchmark mavrisk_options)

# Simulation speed (docs/benchmarks.md): simulated seconds per wall second, octocopter at 1 kHz with RLS.
add_executable(bench_simulation bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE mavrisk_sim benchmark::benchmark mavrisk_options)

# Planners (docs/benchmarks.md): one RIP / RCP_M1 solve at N = 210, the whole Case 3 procedure, growth with N
# and with the number of modes, and the NLopt (dense SLSQP) vs structured IPM comparison.
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE mavrisk_test_nlopt_qp benchmark::benchmark mavrisk_options)

# Fault campaigns (docs/benchmarks.md): flights per minute of the default 17 s plan with RLS, on every core.
add_executable(bench_campaign bench_campaign.cpp)
target_link_libraries(bench_campaign PRIVATE mavrisk_campaign benchmark::benchmark mavrisk_options)
target_compile_definitions(bench_campaign PRIVATE MAVRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Layout search (docs/benchmarks.md): every distinct spin string of an octocopter with faults up to order 2 (< 1 s).
add_executable(bench_search bench_search.cpp)
target_link_libraries(bench_search PRIVATE mavrisk_search benchmark::benchmark mavrisk_options)

# The Python module's overhead (docs/benchmarks.md): the engine calls of mavrisk.margins and mavrisk.simulate
# without Python; tests/bench/bench_python.py times the module against them.
add_executable(bench_python bench_python.cpp)
target_link_libraries(bench_python PRIVATE mavrisk_project benchmark::benchmark mavrisk_options)
target_compile_definitions(bench_python PRIVATE MAVRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Geometry optimiser (docs/benchmarks.md): one evaluation (hexacopter, single faults, 6-D; well under 1 ms) and
# a 6-variable optimisation from 16 starts (< 10 s on 2 cores).
add_executable(bench_optimise bench_optimise.cpp)
target_link_libraries(bench_optimise PRIVATE mavrisk_optimise benchmark::benchmark mavrisk_options)

# Contingency (docs/benchmarks.md): one stop / continue branch (median, max), the whole tree of the plan
# (8 single faults x 0.25 s; target 30 s on 2 cores), campaign flights per minute with online contingency.
add_executable(bench_contingency bench_contingency.cpp)
target_link_libraries(bench_contingency PRIVATE mavrisk_campaign benchmark::benchmark mavrisk_options)
target_compile_definitions(bench_contingency PRIVATE MAVRISK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
