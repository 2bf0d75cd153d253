# Google Benchmark programs (JOINTD_BENCHMARKS). Run them by hand on a quiet machine; they are
# not tests. Figures and how to reproduce them: docs/performance.md.
add_executable(bench_core core_bench.cpp)
target_link_libraries(bench_core PRIVATE jointd_sim_config benchmark::benchmark jointd_warnings)

add_executable(bench_loop loop_bench.cpp)
target_link_libraries(bench_loop PRIVATE jointd_loop benchmark::benchmark benchmark::benchmark_main jointd_warnings)

add_executable(bench_tick tick_bench.cpp)
target_link_libraries(bench_tick PRIVATE jointd_hal_sim jointd_control benchmark::benchmark benchmark::benchmark_main jointd_warnings)

add_executable(bench_can can_bench.cpp)
target_link_libraries(bench_can PRIVATE jointd_cia402_master jointd_simdrive benchmark::benchmark
                      benchmark::benchmark_main jointd_warnings)

# A whole arm's tick over 1 and 2 socketpair buses of simulated drives (docs/performance.md).
add_executable(bench_multi_bus_tick multi_bus_tick.cpp)
target_include_directories(bench_multi_bus_tick PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/can)
target_link_libraries(bench_multi_bus_tick PRIVATE jointd_cia402_master jointd_simdrive benchmark::benchmark
                      jointd_warnings)

# Not Google Benchmark: the SYNC period the drive sees from the master's tick (docs/performance.md).
add_executable(bench_sync_jitter sync_jitter.cpp)
target_include_directories(bench_sync_jitter PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/can)
target_link_libraries(bench_sync_jitter PRIVATE jointd_cia402_master jointd_warnings)

# Not Google Benchmark: a server thread under a flood, real sockets, a few seconds (docs/performance.md).
add_executable(bench_service_flood service_flood.cpp)
target_link_libraries(bench_service_flood PRIVATE jointd_service spdlog::spdlog jointd_warnings)

# One joint's control step without a hook, adaptive and learning, with the ratios (docs/performance.md).
add_executable(bench_step_adaptation step_adaptation.cpp)
target_link_libraries(bench_step_adaptation PRIVATE jointd_control benchmark::benchmark jointd_warnings)

# Not Google Benchmark: SYNC send() against its deadline, without and with the timer's spin tail,
# beside cyclictest (docs/performance.md, "SYNC send error").
add_executable(bench_sync_send_error sync_send_error.cpp)
target_link_libraries(bench_sync_send_error PRIVATE jointd_loop jointd_can jointd_warnings)

# The arm model's cost: inverse dynamics per sample, forward dynamics, one RK4 step of the coupled
# plant, for the pendulum and the URDF arms of config/ (docs/performance.md, "The arm model").
add_executable(bench_arm_model arm_model_bench.cpp)
target_compile_definitions(bench_arm_model PRIVATE JOINTD_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_link_libraries(bench_arm_model PRIVATE jointd_arm_model jointd_control benchmark::benchmark benchmark::benchmark_main
                      jointd_warnings)
# Not Google Benchmark: the worst tick's statistics work after a reader held them, capped and not
# (docs/performance.md, "The statistics drain").
add_executable(bench_stats_drain stats_drain.cpp)
target_link_libraries(bench_stats_drain PRIVATE jointd_loop jointd_warnings)
