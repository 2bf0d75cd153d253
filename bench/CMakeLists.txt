# Google Benchmark programs (JOINTD_BENCHMARKS). Run them by hand on a quiet machine; they are
# not tests.
add_executable(bench_loop loop_bench.cpp)
target_link_libraries(bench_loop PRIVATE jointd_loop benchmark::benchmark benchmark::benchmark_main jointd_warnings)
