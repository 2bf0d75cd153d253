jointd_unit_test(simdrive_tests
  SOURCES
    sim_drive_nmt_test.cpp
    sim_drive_sdo_test.cpp
  LIBS jointd_simdrive)
