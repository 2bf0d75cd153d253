# libFuzzer targets (JOINTD_FUZZ=ON, clang): the config loaders, the CAN codec through the socket
# layer, the simulated drive, the master's frame acceptance and the control socket's request parser. jointd_fuzz_target is in
# tests/CMakeLists.txt; seeds in corpus/<name>/.
jointd_fuzz_target(daemon_config SOURCES daemon_config_fuzz.cpp LIBS jointd_sim_config)
jointd_fuzz_target(simulation_config SOURCES simulation_config_fuzz.cpp LIBS jointd_sim_config)
jointd_fuzz_target(simdrive_config SOURCES simdrive_config_fuzz.cpp LIBS jointd_simdrive_config jointd_config)
jointd_fuzz_target(can_codec SOURCES can_codec_fuzz.cpp LIBS jointd_can)
jointd_fuzz_target(simdrive_frames SOURCES simdrive_frames_fuzz.cpp LIBS jointd_simdrive)
jointd_fuzz_target(master_frames SOURCES master_frames_fuzz.cpp LIBS jointd_cia402_master)
jointd_fuzz_target(service_request SOURCES service_request_fuzz.cpp LIBS jointd_protocol)
# Their ctest runs, sharing JOINTD_FUZZ_TOTAL_SECONDS (tests/CMakeLists.txt).
jointd_fuzz_tests()
