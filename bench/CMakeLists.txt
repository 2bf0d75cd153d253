add_executable(bench_core core_bench.cpp)
target_link_libraries(bench_core PRIVATE jointd_core benchmark::benchmark jointd_warnings)
