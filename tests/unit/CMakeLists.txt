# Replaces global operator new/delete with per-thread counting versions: link it only into test
# programs that assert "no allocation". An object library, so the replacements always link.
add_library(jointd_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(jointd_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_alloc_counter PRIVATE jointd_warnings)
# Interposes malloc and friends with counting versions (support/malloc_counter.hpp): only into
# test programs that assert that a library calling malloc directly (Eigen, KDL) does not.
add_library(jointd_malloc_counter OBJECT support/malloc_counter.cpp)
target_include_directories(jointd_malloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_malloc_counter PRIVATE jointd_warnings)

# The arm model from a URDF (jointd_arm_model): closed forms, errors, no allocation.
jointd_unit_test(arm_model_tests
  SOURCES model/urdf_arm_test.cpp support/malloc_counter_test.cpp
  LIBS jointd_arm_model jointd_alloc_counter jointd_malloc_counter Eigen3::Eigen)

jointd_unit_test(core_tests
  SOURCES
    model/pendulum_test.cpp
    model/lockstep_plant_test.cpp
    trajectory/sine_pulse_test.cpp
    trajectory/smoothing_filter_test.cpp
    trajectory/trajectory_table_test.cpp
    trajectory/arm_tables_test.cpp
    trajectory/resume_test.cpp
    control/controller_test.cpp
    control/arm_predictor_test.cpp
    control/torque_feasibility_test.cpp
    control/joint_limits_test.cpp
    safety/fault_test.cpp
    control/tracking_metrics_test.cpp
    config/yaml_reader_test.cpp
    config/simulation_config_test.cpp
    config/daemon_faults_config_test.cpp
    config/config_paths_test.cpp
    config/daemon_trajectory_end_config_test.cpp
    config/daemon_telemetry_config_test.cpp
    sim/simulator_test.cpp
    sim/arm_runs_test.cpp
    config/arm_config_test.cpp
    sim/paper_claims_test.cpp
    sim/beyond_paper_test.cpp
    report/report_test.cpp
  LIBS jointd_report jointd_config jointd_sim jointd_exit_code)

jointd_unit_test(can_config_tests
  SOURCES config/daemon_can_config_test.cpp config/daemon_buses_config_test.cpp
  LIBS jointd_config)

jointd_unit_test(loop_tests
  SOURCES
    loop/spsc_ring_test.cpp
    loop/periodic_timer_test.cpp
    util/time_conversion_test.cpp
    loop/overrun_policy_test.cpp
    loop/latency_stats_test.cpp
    loop/realtime_test.cpp
    loop/sd_notify_test.cpp
    loop/watchdog_supervisor_test.cpp
    loop/plan_handoff_test.cpp
    loop/arm_tick_test.cpp
    loop/stats_drain_test.cpp
    loop/seqlock_test.cpp
    loop/telemetry_test.cpp
  LIBS jointd_loop)

jointd_unit_test(no_allocation_tests
  SOURCES
    support/alloc_counter_test.cpp
    loop/no_allocation_test.cpp
  LIBS jointd_loop jointd_hal_sim jointd_cia402_master jointd_simdrive jointd_arm_model jointd_alloc_counter)

jointd_unit_test(control_loop_tests
  SOURCES
    loop/control_loop_test.cpp
    loop/control_step_equivalence_test.cpp
    loop/control_loop_faults_test.cpp
    loop/control_loop_safety_test.cpp
    loop/control_loop_service_test.cpp
    loop/control_loop_on_complete_test.cpp
    loop/control_loop_arm_test.cpp
    loop/control_loop_learning_test.cpp
    loop/control_loop_stop_test.cpp
    loop/arm_stop_feedforward_test.cpp
    hal/sim_bus_test.cpp
    daemon/supervisor_test.cpp
    daemon/daemon_state_test.cpp
    daemon/loop_config_test.cpp
    daemon/service_learning_test.cpp
    daemon/service_handler_test.cpp
    daemon/service_trajectory_test.cpp
    daemon/service_arm_test.cpp
    daemon/daemon_test.cpp
    daemon/feedback_budget_test.cpp
    daemon/loop_summary_test.cpp
    daemon/commission_test.cpp
  LIBS jointd_daemon jointd_sim_config jointd_hal_sim jointd_simdrive jointd_alloc_counter)

# The flight recorder: its SHA-256, config block, telemetry rows, recorder, writer and daemon set-up.
jointd_unit_test(flight_recorder_tests
  SOURCES
    util/sha256_test.cpp
    config/flight_recorder_config_test.cpp
    loop/telemetry_csv_test.cpp
    loop/flight_recorder_test.cpp
    loop/telemetry_writer_test.cpp
    daemon/flight_recording_test.cpp
  LIBS jointd_daemon spdlog::spdlog jointd_alloc_counter)

# The shipped unit must pass systemd-analyze verify; the checker must catch what verify only warns about.
add_test(NAME systemd_unit_verifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd/verify-unit ${PROJECT_SOURCE_DIR}/systemd/jointd.service)
add_test(NAME systemd_unit_check_rejects_typos
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd/verify-unit ${CMAKE_CURRENT_SOURCE_DIR}/systemd/typo.service)
set_tests_properties(systemd_unit_verifies systemd_unit_check_rejects_typos PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(systemd_unit_check_rejects_typos PROPERTIES
                     PASS_REGULAR_EXPRESSION "Unknown key 'WatchdogSecs'.*rejected typo.service")

add_subdirectory(can)
add_subdirectory(simdrive)

jointd_unit_test(service_tests
  SOURCES
    service/protocol_test.cpp
    service/control_server_test.cpp
    service/jointctl_test.cpp
    config/service_config_test.cpp
  LIBS jointd_service jointd_ctl)

jointd_unit_test(adaptation_tests
  SOURCES
    identification/pendulum_identification_test.cpp
    config/adaptation_config_test.cpp
    config/daemon_adaptation_config_test.cpp
    control/adaptive_feedforward_test.cpp
    control/iterative_learning_test.cpp
    sim/adaptation_goal_test.cpp
  LIBS jointd_identification jointd_sim_config jointd_alloc_counter)

# Every repository path that README.md, docs/*.md and config/*.yaml's comments
# name exists; and the check finds a missing one (and nothing else) in a small made-up repository.
add_test(NAME doc_paths_exist COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-doc-paths ${PROJECT_SOURCE_DIR})
add_test(NAME doc_paths_check_finds_a_missing_path
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-doc-paths ${CMAKE_CURRENT_SOURCE_DIR}/docs/missing-path)
# README.md's config list: a config of config/ it does not name, and one it names that is gone.
add_test(NAME doc_paths_check_finds_an_unnamed_and_a_missing_config
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-doc-paths ${CMAKE_CURRENT_SOURCE_DIR}/docs/unnamed-config)
set_tests_properties(doc_paths_exist doc_paths_check_finds_a_missing_path doc_paths_check_finds_an_unnamed_and_a_missing_config
                     PROPERTIES LABELS unit TIMEOUT 30)
set_tests_properties(doc_paths_check_finds_an_unnamed_and_a_missing_config PROPERTIES PASS_REGULAR_EXPRESSION
  "README.md:3: config/gone.yaml does not exist\nREADME.md: config/unnamed.yaml is not named [^\n]*\ncheck-doc-paths: 2 paths named in 3 files, 1 missing; 1 config\\(s\\) not in README.md")
set_tests_properties(doc_paths_check_finds_a_missing_path PROPERTIES
                     PASS_REGULAR_EXPRESSION "README.md:3: src/no/such/file.cpp does not exist\ncheck-doc-paths: 2 paths named in 2 files, 1 missing")

# Every #include "..." and every CMake link line of src/ and hal/ points down the layers
# (docs/design.md, "Layers"); and the check finds an upward include, and an upward link, a library
# the layer may not link and a PUBLIC link no header needs (and nothing else), in small made-up trees.
add_test(NAME layers_point_down COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers ${PROJECT_SOURCE_DIR})
add_test(NAME layers_check_finds_an_upward_include
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers ${CMAKE_CURRENT_SOURCE_DIR}/layers/upward-include)
add_test(NAME layers_check_finds_bad_links
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers ${CMAKE_CURRENT_SOURCE_DIR}/layers/upward-link)
set_tests_properties(layers_point_down layers_check_finds_an_upward_include layers_check_finds_bad_links
                     PROPERTIES LABELS unit TIMEOUT 30)
set_tests_properties(layers_check_finds_an_upward_include PROPERTIES
                     PASS_REGULAR_EXPRESSION "^src/model/pendulum.hpp:3: loop/control_loop.hpp: model includes loop, which is not below it\ncheck-layers: 4 includes in 4 files, 1 not pointing down; 0 links of 0 targets, 0 not as the layers allow\n$")
set_tests_properties(layers_check_finds_bad_links PROPERTIES PASS_REGULAR_EXPRESSION
  "^src/CMakeLists.txt:4: jointd_model links jointd_loop: model links loop, which is not below it\nsrc/CMakeLists.txt:7: jointd_loop links Eigen3::Eigen PUBLIC, but no header of jointd_loop includes Eigen/...: make it PRIVATE\nsrc/CMakeLists.txt:7: jointd_loop links yaml-cpp: loop may not \\(from config up only\\)\ncheck-layers: 3 includes in 4 files, 0 not pointing down; 5 links of 2 targets, 3 not as the layers allow\n$")

# Trajectories of the whole arm: the quintic waypoint path, its limit checks, arm_moves.
jointd_unit_test(arm_trajectory_tests
  SOURCES
    trajectory/quintic_test.cpp
    trajectory/waypoint_path_test.cpp
    control/arm_path_check_test.cpp
    config/arm_trajectory_config_test.cpp
  LIBS jointd_sim_config)
