# Benchmarks (Google Benchmark): speed targets are measured here, never asserted in tests.
# Run: build/release/tests/bench/bench_core --benchmark_min_time=0.5
find_package(benchmark REQUIRED)

add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE mavrisk_core benchmark::benchmark mavrisk_options)
