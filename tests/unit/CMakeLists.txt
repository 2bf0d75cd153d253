jointd_unit_test(core_tests
  SOURCES
    model/pendulum_test.cpp
    trajectory/sine_pulse_test.cpp
    trajectory/smoothing_filter_test.cpp
    trajectory/trajectory_table_test.cpp
    control/controller_test.cpp
    control/tracking_metrics_test.cpp
    config/yaml_reader_test.cpp
    config/simulation_config_test.cpp
    sim/lockstep_plant_test.cpp
    sim/simulator_test.cpp
    sim/paper_claims_test.cpp
  LIBS jointd_core)
add_subdirectory(can)
add_subdirectory(simdrive)
