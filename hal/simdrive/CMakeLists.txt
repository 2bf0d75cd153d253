# The simulated CiA 402 drive: the drive logic as a library (pure, unit-tested without CAN) and
# jointd-simdrive, which runs it on a SocketCAN interface.
add_library(jointd_simdrive
  drive_units.cpp
  power_state_machine.cpp
  object_dictionary.cpp
  pdo_parameters.cpp
  drive_profile.cpp
  drive_plant.cpp
  fault_injector.cpp
  sim_drive.cpp
  simdrive_config.cpp
  drive_log.cpp
  drive_bus.cpp
)
# Users include "hal/simdrive/<header>.hpp": the include root is the project root.
target_include_directories(jointd_simdrive PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jointd_simdrive PUBLIC jointd_can jointd_core
                      PRIVATE spdlog::spdlog jointd_warnings)

add_executable(jointd-simdrive simdrive_main.cpp)
target_link_libraries(jointd-simdrive PRIVATE jointd_simdrive jointd_version CLI11::CLI11 spdlog::spdlog
                      jointd_warnings)

install(TARGETS jointd-simdrive RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
