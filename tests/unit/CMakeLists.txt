# Replaces global operator new/delete with per-thread counting versions: link it only into test
# programs that assert "no allocation". An object library, so the replacements always link.
add_library(jointd_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(jointd_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_alloc_counter PRIVATE jointd_warnings)

jointd_unit_test(loop_tests
  SOURCES
    loop/spsc_ring_test.cpp
    loop/periodic_timer_test.cpp
    loop/overrun_policy_test.cpp
    loop/latency_stats_test.cpp
    loop/realtime_test.cpp
    loop/sd_notify_test.cpp
    loop/watchdog_supervisor_test.cpp
  LIBS jointd_loop)
target_include_directories(loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/notify_socket.hpp

jointd_unit_test(no_allocation_tests
  SOURCES
    support/alloc_counter_test.cpp
    loop/no_allocation_test.cpp
  LIBS jointd_loop jointd_alloc_counter)
