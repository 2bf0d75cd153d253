jointd_unit_test(simdrive_tests
  SOURCES
    power_state_machine_test.cpp
    sim_drive_nmt_test.cpp
    sim_drive_cia402_test.cpp
    sim_drive_timing_test.cpp
    fault_injection_test.cpp
    drive_units_test.cpp
    malformed_input_test.cpp
    ../config/simdrive_config_test.cpp
    drive_bus_test.cpp
    sim_drive_sdo_test.cpp
    pdo_parameters_test.cpp
    sim_drive_pdo_test.cpp
    sim_drive_real_drive_test.cpp
    sim_drive_imperfections_test.cpp
    sim_drive_own_clock_test.cpp
  LIBS jointd_simdrive_config jointd_config)
