# The simulated CiA 402 drive: the drive logic as a library (pure, unit-tested without CAN) and its
# transport on SocketCAN. The program jointd-simdrive and its config reader are above hal
# (src/app/simdrive_main.cpp, src/config/simdrive_config.hpp).
add_library(jointd_simdrive
  drive_units.cpp
  power_state_machine.cpp
  object_dictionary.cpp
  pdo_parameters.cpp
  drive_profile.cpp
  drive_plant.cpp
  arm_plant.cpp
  fault_injector.cpp
  sim_drive.cpp
  drive_log.cpp
  drive_bus.cpp
  eds_writer.cpp
)
# Users include "hal/simdrive/<header>.hpp": the include root is the project root.
target_include_directories(jointd_simdrive PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jointd_simdrive PUBLIC jointd_can jointd_model PRIVATE spdlog::spdlog jointd_warnings)
