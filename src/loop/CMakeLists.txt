# The real-time loop's building blocks: RT thread set-up, periodic timer, overrun policy,
# latency statistics, the telemetry ring (header-only) and the systemd notification client.
# No JSON: the end-of-run summary is the daemon's (daemon/loop_summary.hpp).
# Nothing here logs: what the daemon should report is returned as values.
add_library(jointd_loop
  latency_stats.cpp
  overrun_policy.cpp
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
target_link_libraries(jointd_loop PUBLIC jointd_hal jointd_control jointd_exit_code Threads::Threads
                      PRIVATE jointd_io jointd_warnings)
