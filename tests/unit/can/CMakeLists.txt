jointd_unit_test(can_tests
  SOURCES
    frame_test.cpp
    cob_id_test.cpp
    nmt_test.cpp
    sync_test.cpp
    emcy_test.cpp
    sdo_test.cpp
    sdo_abort_test.cpp
    pdo_map_test.cpp
    cia402_state_test.cpp
    bus_load_test.cpp
    bus_timing_test.cpp
    error_frame_test.cpp
    can_socket_test.cpp
    torque_permille_test.cpp
    drive_units_test.cpp
  LIBS jointd_can)

jointd_unit_test(eds_tests SOURCES eds_test.cpp LIBS jointd_can_eds)

jointd_unit_test(cia402_master_tests
  SOURCES cia402_master_test.cpp cia402_arm_test.cpp cia402_lifecycle_test.cpp
  LIBS jointd_cia402_master jointd_simdrive jointd_exit_code jointd_alloc_counter)

# Commissioning against a scripted drive thread on a socketpair: every wait is bounded (SDO
# timeouts of 50..200 ms, boot-up 200 ms, mode switch 100 ms); the TIMEOUT is the backstop.
add_executable(drive_commissioning_tests drive_commissioning_test.cpp drive_readback_test.cpp)
target_link_libraries(drive_commissioning_tests PRIVATE jointd_cia402_master GTest::gtest GTest::gmock
                      GTest::gtest_main jointd_warnings)
target_include_directories(drive_commissioning_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
gtest_discover_tests(drive_commissioning_tests PROPERTIES LABELS unit TIMEOUT 30
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)

# The SDO client against a scripted drive thread on a socketpair. Every wait is bounded (50 ms
# client timeouts, 2 s for the server thread); the TIMEOUT is the backstop.
add_executable(sdo_client_tests sdo_client_test.cpp)
target_link_libraries(sdo_client_tests PRIVATE jointd_cia402_master GTest::gtest GTest::gmock GTest::gtest_main
                      jointd_warnings)
target_include_directories(sdo_client_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
gtest_discover_tests(sdo_client_tests PROPERTIES LABELS unit TIMEOUT 30
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)
