# The core library: model, trajectory, control, config, offline simulator. No I/O threads, no
# hardware: everything the executables and the HAL backends share.
add_library(jointd_core
  model/pendulum.cpp
  trajectory/sine_pulse.cpp
  trajectory/smoothing_filter.cpp
  trajectory/trajectory_table.cpp
  control/controller.cpp
  control/control_step.cpp
  control/adaptive_feedforward.cpp
  control/iterative_learning.cpp
  control/joint_limits.cpp
  control/torque_feasibility.cpp
  control/tracking_metrics.cpp
  control/tracking_csv.cpp
  safety/fault.cpp
  config/yaml_reader.cpp
  config/joint_config.cpp
  config/service_config.cpp
  config/simulation_config.cpp
  config/adaptation_config.cpp
  config/report_config.cpp
  config/daemon_config.cpp
  config/flight_recorder_config.cpp
  config/config_paths.cpp
  util/sha256.cpp
  sim/lockstep_plant.cpp
  sim/simulator.cpp
  sim/run_output.cpp
  sim/learning_run.cpp
  sim/report.cpp
  identification/pendulum_identification.cpp
)
target_include_directories(jointd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# jointd_can: the config reads a drive's set-up into hal/can/drive_setup.hpp and checks its PDO
# mapping there (jointd_can's own clock comes from jointd_core: a cycle CMake allows for static
# libraries).
target_link_libraries(jointd_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json jointd_can
                      PRIVATE jointd_warnings)
target_compile_definitions(jointd_core PRIVATE
  JOINTD_SOURCE_DATA_DIR="${JOINTD_SOURCE_DATA_DIR}" JOINTD_INSTALL_DATA_DIR="${JOINTD_INSTALL_DATA_DIR}")

add_subdirectory(loop)

# The daemon's orchestration: start-up, supervision, shutdown, logging.
add_subdirectory(service)

# The daemon's orchestration: start-up, supervision, service mode, shutdown, logging.
add_library(jointd_daemon daemon/daemon.cpp daemon/supervisor.cpp daemon/joint_backend.cpp daemon/loop_config.cpp
            daemon/service_handler.cpp daemon/service_learning.cpp daemon/logging.cpp
            daemon/flight_recording.cpp)
target_link_libraries(jointd_daemon PUBLIC jointd_loop jointd_hal jointd_cia402_master jointd_service spdlog::spdlog
                      PkgConfig::SYSTEMD PRIVATE jointd_warnings)
target_compile_definitions(jointd_daemon PRIVATE JOINTD_VERSION="${PROJECT_VERSION}")  # in flight records

# --version of every program (app/version.hpp): only this file sees the commit, so a new commit
# recompiles one file.
add_library(jointd_version STATIC app/version.cpp)
target_include_directories(jointd_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_version PUBLIC CLI11::CLI11 PRIVATE jointd_warnings)
target_compile_definitions(jointd_version PRIVATE JOINTD_VERSION="${PROJECT_VERSION}"
                           JOINTD_GIT_COMMIT="${JOINTD_GIT_COMMIT}")

# jointctl's logic (command line, printing), apart from its main so that tests can run it.
add_library(jointd_ctl ctl/jointctl.cpp)
target_link_libraries(jointd_ctl PUBLIC jointd_service PRIVATE jointd_version CLI11::CLI11 jointd_warnings)

add_executable(jointctl app/jointctl_main.cpp)
target_link_libraries(jointctl PRIVATE jointd_ctl jointd_warnings)

add_executable(jointsim app/jointsim_main.cpp)
target_link_libraries(jointsim PRIVATE jointd_core jointd_version CLI11::CLI11 jointd_warnings)

add_executable(jointd app/jointd_main.cpp)
target_link_libraries(jointd PRIVATE jointd_daemon jointd_version CLI11::CLI11 jointd_warnings)

install(TARGETS jointd jointsim jointctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot-run.gp DESTINATION ${CMAKE_INSTALL_DATADIR}/jointd)
