jointd_test_timeout(jointd_daemon_timeout 60)
# All the daemon test programs (`cmake --build B --target jointd_daemon_tests`), with what they run.
add_custom_target(jointd_daemon_tests)
add_dependencies(jointd_daemon_tests daemon_tests service_process_tests bad_config_tests)

# jointd and jointsim as processes (label "daemon"): real binaries, real signals, a real notify socket.
add_executable(daemon_tests jointd_process_test.cpp jointd_arm_test.cpp drive_eds_test.cpp)
target_link_libraries(daemon_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gmock GTest::gtest_main
                      jointd_warnings)
target_include_directories(daemon_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(daemon_tests PRIVATE JOINTD_EXE="$<TARGET_FILE:jointd>" JOINTSIM_EXE="$<TARGET_FILE:jointsim>"
                           JOINTCTL_EXE="$<TARGET_FILE:jointctl>" JOINTD_SIMDRIVE_EXE="$<TARGET_FILE:jointd-simdrive>")
add_dependencies(daemon_tests jointd jointsim jointctl jointd-simdrive)
gtest_discover_tests(daemon_tests PROPERTIES LABELS daemon RUN_SERIAL TRUE TIMEOUT ${jointd_daemon_timeout}
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)

# jointd in service mode over its control socket.
add_executable(service_process_tests jointd_service_test.cpp)
target_link_libraries(service_process_tests PRIVATE jointd_protocol GTest::gtest GTest::gmock GTest::gtest_main
                      jointd_warnings)
target_include_directories(service_process_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(service_process_tests PRIVATE JOINTD_EXE="$<TARGET_FILE:jointd>")
add_dependencies(service_process_tests jointd)
gtest_discover_tests(service_process_tests PROPERTIES LABELS daemon RUN_SERIAL TRUE TIMEOUT ${jointd_daemon_timeout}
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)

# The bad-config corpus (tests/data/bad-configs) against jointd, jointsim and jointd-simdrive.
add_executable(bad_config_tests bad_configs_test.cpp)
target_link_libraries(bad_config_tests PRIVATE GTest::gtest GTest::gmock GTest::gtest_main jointd_warnings)
target_include_directories(bad_config_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(bad_config_tests PRIVATE JOINTD_EXE="$<TARGET_FILE:jointd>" JOINTSIM_EXE="$<TARGET_FILE:jointsim>"
                           JOINTD_SIMDRIVE_EXE="$<TARGET_FILE:jointd-simdrive>"
                           JOINTD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           JOINTD_BAD_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/tests/data/bad-configs")
add_dependencies(bad_config_tests jointd jointsim jointd-simdrive)
# One test per corpus file, found when the program is listed after a build: a new or changed file
# rebuilds it, so that the list is current.
file(GLOB bad_configs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/bad-configs/*.yaml)
set_source_files_properties(bad_configs_test.cpp PROPERTIES OBJECT_DEPENDS "${bad_configs}")
gtest_discover_tests(bad_config_tests PROPERTIES LABELS daemon TIMEOUT ${jointd_daemon_timeout}
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30)

# config/arm.yaml (six joints over can0 and can1, the compact mapping) passes --check-config with
# each bus's timing budget under 70 % (docs/drives.md, "The bus timing budget").
add_test(NAME arm_yaml_fits_its_buses COMMAND jointd --check-config config/arm.yaml WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(arm_yaml_fits_its_buses PROPERTIES LABELS daemon TIMEOUT 30 PASS_REGULAR_EXPRESSION
  "bus can0: 3 drives at 1000 Hz, 1 Mbit/s: cycle 685 bits = 68.5 % of the period[^\n]*\n[^\n]*bus can1: 3 drives at 1000 Hz, 1 Mbit/s: cycle 685 bits = 68.5 %[^\n]*\nconfig/arm.yaml: valid")
