# find_package(jointd): jointd::control (model, trajectory, control; Eigen is part of its API) and
# jointd::can (the CANopen / CiA 402 codec, the SocketCAN socket and the CiA 402 master).
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
include(${CMAKE_CURRENT_LIST_DIR}/jointdTargets.cmake)
