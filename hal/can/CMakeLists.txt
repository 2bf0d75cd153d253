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
  pdo_map.cpp
  cia402_state.cpp
  bus_load.cpp
  bus_timing.cpp
  error_frame.cpp
  can_socket.cpp
)
# The codec's and the socket's headers (installed: the exported package's jointd::can_codec).
jointd_public_headers(jointd_can ${PROJECT_SOURCE_DIR}
  hal/can/bus_load.hpp
  hal/can/bus_timing.hpp
  hal/can/can_error.hpp
  hal/can/can_socket.hpp
  hal/can/cia402_codec.hpp
  hal/can/cia402_objects.hpp
  hal/can/cia402_state.hpp
  hal/can/cob_id.hpp
  hal/can/decode_status.hpp
  hal/can/drive_setup.hpp
  hal/can/drive_units.hpp
  hal/can/emcy.hpp
  hal/can/error_frame.hpp
  hal/can/frame.hpp
  hal/can/little_endian.hpp
  hal/can/nmt.hpp
  hal/can/pdo_map.hpp
  hal/can/sdo.hpp
  hal/can/sdo_abort.hpp
  hal/can/sync.hpp
)
# CanSocket's deadlines are util/monotonic_clock.hpp's.
target_link_libraries(jointd_can PUBLIC jointd_util PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# The CiA 402 master: jointd's JointBus on SocketCAN.
add_library(jointd_cia402_master cia402_master.cpp cia402_arm.cpp sdo_client.cpp drive_commissioning.cpp drive_readback.cpp
            heartbeat_producer.cpp sync_keeper.cpp)
jointd_public_headers(jointd_cia402_master ${PROJECT_SOURCE_DIR} hal/can/cia402_arm.hpp hal/can/cia402_master.hpp
                      hal/can/drive_commissioning.hpp hal/can/drive_readback.hpp hal/can/heartbeat_producer.hpp hal/can/rx_drops.hpp
                      hal/can/sdo_client.hpp hal/can/sync_keeper.hpp)
target_link_libraries(jointd_cia402_master PUBLIC jointd_can jointd_hal PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

# A drive's EDS (CiA 306) and the check of a drive's configuration against it: start-up only,
# for the config loader (not part of the installed API).
add_library(jointd_can_eds eds.cpp eds_check.cpp)
target_include_directories(jointd_can_eds PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(jointd_can_eds PUBLIC jointd_can PRIVATE PkgConfig::INIH $<BUILD_INTERFACE:jointd_warnings>)
