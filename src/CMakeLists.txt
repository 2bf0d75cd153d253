# One library per layer (docs/design.md, "Layers"), each linking only the layers below it, PUBLIC
# only what its headers include; scripts/check-layers checks the includes and these link lines.
# The pure layers (util, model, trajectory, control) link neither yaml-cpp nor spdlog and do no
# file I/O. Exported (find_package(jointd), see the end of this file): util, safety, model,
# trajectory, control (jointd::control), and hal/'s interface and CAN libraries (jointd::can);
# the headers listed here are installed under include/jointd/ with the paths used here.
add_library(jointd_util util/sha256.cpp)
jointd_public_headers(jointd_util ${CMAKE_CURRENT_SOURCE_DIR} util/identifier.hpp util/monotonic_clock.hpp util/sha256.hpp
                      util/time_conversion.hpp)
target_link_libraries(jointd_util PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The fault kinds and reactions: shared by the HAL, the loop, the config and the daemon.
add_library(jointd_safety safety/fault.cpp)
jointd_public_headers(jointd_safety ${CMAKE_CURRENT_SOURCE_DIR} safety/fault.hpp)
target_link_libraries(jointd_safety PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The programs' exit codes (safety/exit_code.hpp): the loop's and the daemon's, not exported.
add_library(jointd_exit_code safety/exit_code.cpp)
target_include_directories(jointd_exit_code PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_exit_code PUBLIC jointd_safety PRIVATE jointd_warnings)

add_library(jointd_model model/pendulum.cpp model/lockstep_plant.cpp model/arm_rk4.cpp)
jointd_public_headers(jointd_model ${CMAKE_CURRENT_SOURCE_DIR} model/arm_dynamics.hpp model/arm_rk4.hpp
                      model/command_delay.hpp model/joint_array.hpp model/lockstep_plant.hpp model/pendulum.hpp
                      model/pendulum_arm.hpp model/pendulum_regressor.hpp)
target_link_libraries(jointd_model PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The arm from a URDF (UrdfArm): urdfdom parses, Orocos KDL computes. Its own library, not
# exported, so that only what builds an arm model links them (and the exported package does not
# need them); its headers are not installed.
add_library(jointd_arm_model model/urdf_arm.cpp model/urdf_to_kdl.cpp)
target_include_directories(jointd_arm_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(jointd_arm_model SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(jointd_arm_model PUBLIC jointd_model PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model
                     
                      console_bridge::console_bridge jointd_warnings)

add_library(jointd_trajectory
  trajectory/sine_pulse.cpp
  trajectory/smoothing_filter.cpp
  trajectory/trajectory_table.cpp
  trajectory/arm_tables.cpp
  trajectory/quintic.cpp
  trajectory/waypoint_path.cpp
  trajectory/arm_trajectory.cpp
)
jointd_public_headers(jointd_trajectory ${CMAKE_CURRENT_SOURCE_DIR} trajectory/arm_tables.hpp
                      trajectory/arm_trajectory.hpp trajectory/quintic.hpp trajectory/sine_pulse.hpp
                      trajectory/smoothing_filter.hpp trajectory/trajectory_bounds.hpp trajectory/trajectory_table.hpp
                      trajectory/waypoint_path.hpp)
target_link_libraries(jointd_trajectory PUBLIC jointd_model PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

add_library(jointd_control
  control/controller.cpp
  control/arm_predictor.cpp
  control/control_step.cpp
  control/adaptive_feedforward.cpp
  control/iterative_learning.cpp
  control/joint_limits.cpp
  control/torque_feasibility.cpp
  control/tracking_metrics.cpp
  control/arm_path_check.cpp
)
jointd_public_headers(jointd_control ${CMAKE_CURRENT_SOURCE_DIR} control/adaptive_feedforward.hpp control/arm_predictor.hpp
                      control/arm_path_check.hpp control/control_step.hpp control/controller.hpp control/iterative_learning.hpp
                      control/joint_limits.hpp control/torque_feasibility.hpp control/tracking_metrics.hpp)
target_link_libraries(jointd_control PUBLIC jointd_trajectory PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The tracking CSV's columns, written by jointsim and jointd's telemetry, read by identification
# (stdio and files: not a pure layer).
add_library(jointd_io io/tracking_csv.cpp)
target_include_directories(jointd_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_io PRIVATE jointd_warnings)

add_library(jointd_identification identification/pendulum_identification.cpp)
target_link_libraries(jointd_identification PUBLIC jointd_model jointd_io PRIVATE jointd_control jointd_warnings)

# The offline lock-step simulator and jointsim's outputs (tables, JSON, CSV, gnuplot figures).
add_library(jointd_sim sim/simulator.cpp sim/learning_run.cpp sim/run_output.cpp)
target_link_libraries(jointd_sim PUBLIC jointd_tick nlohmann_json::nlohmann_json PRIVATE jointd_io jointd_warnings)
target_compile_definitions(jointd_sim PRIVATE
  JOINTD_SOURCE_DATA_DIR="${JOINTD_SOURCE_DATA_DIR}" JOINTD_INSTALL_DATA_DIR="${JOINTD_INSTALL_DATA_DIR}")

# YAML → the typed, validated structs of the layers below (jointd_can: a drive's set-up is
# hal/can/drive_setup.hpp, its PDO mapping is checked there).
add_library(jointd_config
  config/yaml_reader.cpp
  config/joint_config.cpp
  config/arm_trajectory_config.cpp
  config/service_config.cpp
  config/adaptation_config.cpp
  config/report_config.cpp
  config/daemon_config.cpp
  config/drive_eds.cpp
  config/flight_recorder_config.cpp
  config/config_paths.cpp
  config/config_kind.cpp
  config/arm_config.cpp
)
target_link_libraries(jointd_config PUBLIC jointd_control jointd_safety jointd_can jointd_arm_model yaml-cpp
                      PRIVATE urdfdom::urdfdom_model jointd_can_eds jointd_warnings)

# jointsim's configs, and a jointd config's experiment on the offline simulator (to_sim_run).
add_library(jointd_sim_config config/simulation_config.cpp)
target_link_libraries(jointd_sim_config PUBLIC jointd_config jointd_sim PRIVATE jointd_warnings)

# jointsim report: the docs' tables and figures from config/report.yaml's sections.
add_library(jointd_report report/report.cpp)
target_include_directories(jointd_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_report PRIVATE jointd_sim_config jointd_warnings)

add_subdirectory(loop)

# The control socket: its protocol and client (jointctl's), its server (the daemon's).
add_subdirectory(service)

# The daemon's orchestration: start-up, supervision, service mode, shutdown, logging.
# PUBLIC: what its headers include (the loop, the CAN master, the server's seam, the config, JSON).
add_library(jointd_daemon daemon/daemon.cpp daemon/daemon_state.cpp daemon/supervisor.cpp daemon/joint_backend.cpp
            daemon/feedback_budget.cpp daemon/event_logger.cpp daemon/loop_config.cpp
            daemon/service_handler.cpp daemon/service_learning.cpp daemon/logging.cpp
            daemon/flight_recording.cpp daemon/drive_report.cpp daemon/commission.cpp daemon/loop_summary.cpp)
target_link_libraries(jointd_daemon PUBLIC jointd_loop jointd_cia402_master jointd_service jointd_config
                      jointd_exit_code nlohmann_json::nlohmann_json
                      PRIVATE jointd_hal_sim jointd_util spdlog::spdlog PkgConfig::SYSTEMD jointd_can_eds jointd_warnings)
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
target_include_directories(jointd_ctl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_ctl PUBLIC nlohmann_json::nlohmann_json PRIVATE jointd_protocol jointd_version CLI11::CLI11
                      jointd_warnings)

add_executable(jointctl app/jointctl_main.cpp)
target_link_libraries(jointctl PRIVATE jointd_ctl jointd_warnings)

add_executable(jointsim app/jointsim_main.cpp)
target_link_libraries(jointsim PRIVATE jointd_report jointd_identification jointd_config jointd_sim jointd_version
                      CLI11::CLI11 jointd_warnings)

add_executable(jointd app/jointd_main.cpp)
target_link_libraries(jointd PRIVATE jointd_daemon jointd_version CLI11::CLI11 spdlog::spdlog jointd_warnings)

# jointd-simdrive: simulated CiA 402 drives (hal/simdrive) on a SocketCAN interface, and its config reader.
add_library(jointd_simdrive_config config/simdrive_config.cpp)
target_include_directories(jointd_simdrive_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jointd_simdrive_config PUBLIC jointd_simdrive PRIVATE jointd_config jointd_arm_model jointd_warnings)

add_executable(jointd-simdrive app/simdrive_main.cpp)
target_link_libraries(jointd-simdrive PRIVATE jointd_simdrive_config jointd_config jointd_version CLI11::CLI11
                      spdlog::spdlog jointd_warnings)

install(TARGETS jointd jointsim jointctl jointd-simdrive RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot-run.gp DESTINATION ${CMAKE_INSTALL_DATADIR}/jointd)
