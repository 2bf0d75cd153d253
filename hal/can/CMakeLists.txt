# The CAN backend's foundation: the CANopen / CiA 402 codec (pure, no I/O) and the SocketCAN
# socket. The CiA 402 master and the simulated drive build on it. Users include
# "hal/can/<header>.hpp": the include root is the project root.
add_library(jointd_can
  frame.cpp
  decode_status.cpp
  nmt.cpp
  sync.cpp
  emcy.cpp
  sdo.cpp
  sdo_abort.cpp
  pdo.cpp
  pdo_map.cpp
  cia402_state.cpp
  bus_load.cpp
  bus_timing.cpp
  error_frame.cpp
  can_socket.cpp
)
# The master's headers (jointd_cia402_master's); every other header of hal/can is the codec's.
set(master_headers cia402_master.hpp cia402_arm.hpp sdo_client.hpp drive_commissioning.hpp heartbeat_producer.hpp
    sync_keeper.hpp)
file(GLOB codec_headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
list(REMOVE_ITEM codec_headers ${master_headers} eds.hpp eds_check.hpp)
list(TRANSFORM codec_headers PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(TRANSFORM master_headers PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
jointd_public_headers(jointd_can ${PROJECT_SOURCE_DIR} ${codec_headers})
# CanSocket's deadlines are util/monotonic_clock.hpp's.
target_link_libraries(jointd_can PUBLIC jointd_util PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The CiA 402 master: jointd's JointBus on SocketCAN.
add_library(jointd_cia402_master cia402_master.cpp cia402_arm.cpp sdo_client.cpp drive_commissioning.cpp heartbeat_producer.cpp
            sync_keeper.cpp)
jointd_public_headers(jointd_cia402_master ${PROJECT_SOURCE_DIR} ${master_headers})
target_link_libraries(jointd_cia402_master PUBLIC jointd_can jointd_hal PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# A drive's EDS (CiA 306) and the check of a drive's configuration against it: start-up only,
# for the config loader (not part of the installed API).
add_library(jointd_can_eds eds.cpp eds_check.cpp)
target_include_directories(jointd_can_eds PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(jointd_can_eds PUBLIC jointd_can PRIVATE PkgConfig::INIH $<BUILD_INTERFACE:jointd_warnings>)
