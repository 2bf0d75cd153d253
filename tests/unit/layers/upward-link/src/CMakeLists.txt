# A made-up tree for scripts/check-layers (tests/unit/CMakeLists.txt): three link lines the layers
# do not allow, and two they do.
add_library(jointd_model model/pendulum.cpp)
target_link_libraries(jointd_model PRIVATE jointd_loop)

add_library(jointd_loop loop/control_loop.cpp)
target_link_libraries(jointd_loop PUBLIC jointd_model Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:jointd_warnings>
                      yaml-cpp)
