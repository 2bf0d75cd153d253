# find_package(jointd): jointd::control (model, trajectory, control; Eigen is part of its API),
# jointd::can (the CiA 402 master, with the CANopen / CiA 402 codec and the SocketCAN socket) and
# jointd::can_codec (the codec and the socket alone). Headers: #include <jointd/control/controller.hpp>.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
include(${CMAKE_CURRENT_LIST_DIR}/jointdTargets.cmake)
