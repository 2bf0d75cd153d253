# The joint-bus interface and its backends.
add_library(jointd_hal
  joint_bus.cpp
  sim/sim_bus.cpp
)
target_include_directories(jointd_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(jointd_hal PUBLIC jointd_core PRIVATE jointd_warnings)
