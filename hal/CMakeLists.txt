# The joint-bus interface (exported with the CAN libraries: jointd::can implements it) and the
# in-process plant behind it. Users include "hal/<header>.hpp": the include root is the project root.
add_library(jointd_hal joint_bus.cpp)
jointd_public_headers(jointd_hal ${PROJECT_SOURCE_DIR} hal/drive_state.hpp hal/joint_bus.hpp)
target_link_libraries(jointd_hal PUBLIC jointd_model jointd_safety jointd_util PRIVATE $<BUILD_INTERFACE:jointd_warnings>)

add_library(jointd_hal_sim sim/sim_bus.cpp)
target_link_libraries(jointd_hal_sim PUBLIC jointd_hal PRIVATE jointd_warnings)
