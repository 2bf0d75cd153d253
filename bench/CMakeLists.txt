# Google Benchmark programs (JOINTD_BENCHMARKS). Run them by hand on a quiet machine; they are
# not tests. Figures and how to reproduce them: docs/performance.md.
add_executable(bench_core core_bench.cpp)
target_link_libraries(bench_core PRIVATE jointd_core benchmark::benchmark jointd_warnings)

add_executable(bench_loop loop_bench.cpp)
target_link_libraries(bench_loop PRIVATE jointd_loop benchmark::benchmark benchmark::benchmark_main jointd_warnings)
