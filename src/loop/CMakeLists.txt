# The arm's tick (arm_tick.*: pure, clock-free, with the overrun policy, the stop profile, the plan
# hand-off and the telemetry records it uses): the one tick jointd's loop and the offline simulator run.
add_library(jointd_tick arm_tick.cpp overrun_policy.cpp)
target_include_directories(jointd_tick PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jointd_tick PUBLIC jointd_hal jointd_control jointd_exit_code PRIVATE jointd_warnings)

# The real-time loop's building blocks: RT thread set-up, periodic timer, latency statistics and
# their drain, the telemetry ring (header-only) and the systemd notification client.
# No JSON: the end-of-run summary is the daemon's (daemon/loop_summary.hpp).
# Nothing here logs: what the daemon should report is returned as values.
add_library(jointd_loop
  latency_stats.cpp
  stats_drain.cpp
  periodic_timer.cpp
  realtime.cpp
  sd_notify.cpp
  watchdog_supervisor.cpp
  control_loop.cpp
  telemetry_writer.cpp
  telemetry_csv.cpp
  flight_recorder.cpp
)
target_include_directories(jointd_loop PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(jointd_loop PUBLIC jointd_tick jointd_hal jointd_control Threads::Threads
                      PRIVATE jointd_io jointd_warnings)
