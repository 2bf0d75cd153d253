# The CAN backend's foundation: the CANopen / CiA 402 codec (pure, no I/O) and the SocketCAN
# socket. The CiA 402 master and the simulated drive build on it.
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
# Users include "hal/can/<header>.hpp": the include root is the project root. jointd_core brings
# the loop's clock (loop/monotonic_clock.hpp), which CanSocket's deadlines use.
target_include_directories(jointd_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jointd_can PUBLIC jointd_core PRIVATE jointd_warnings)

# The CiA 402 master: jointd's JointBus on SocketCAN.
add_library(jointd_cia402_master cia402_master.cpp sdo_client.cpp drive_commissioning.cpp heartbeat_producer.cpp)
target_link_libraries(jointd_cia402_master PUBLIC jointd_can jointd_hal PRIVATE jointd_warnings)
