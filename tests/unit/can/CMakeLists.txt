jointd_unit_test(can_tests
  SOURCES
    frame_test.cpp
    cob_id_test.cpp
    nmt_test.cpp
    sync_test.cpp
    emcy_test.cpp
    sdo_test.cpp
    sdo_abort_test.cpp
    pdo_test.cpp
    cia402_state_test.cpp
    bus_load_test.cpp
    error_frame_test.cpp
    can_socket_test.cpp
    torque_permille_test.cpp
  LIBS jointd_can)

jointd_unit_test(cia402_master_tests
  SOURCES cia402_master_test.cpp sdo_client_test.cpp
  LIBS jointd_cia402_master jointd_simdrive)
