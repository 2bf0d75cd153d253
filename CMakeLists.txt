cmake_minimum_required(VERSION 3.25)
project(jointd VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(JOINTD_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(JOINTD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JOINTD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(JOINTD_FUZZ "Build the libFuzzer targets (tests/fuzz) and their ctest runs (label fuzz); clang only" OFF)

include(GNUInstallDirs)
# The programs, the unit and the example config; the exported package is component "dev".
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# The arm model (src/model/urdf_arm.*): Orocos KDL's dynamics and urdfdom's URDF parser
# (console_bridge comes with urdfdom: its messages are captured into the model's errors).
find_package(orocos_kdl 1.5 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# The drives' EDS files (CiA 306, INI) are read with libinih (Debian libinih-dev).
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
find_package(GTest REQUIRED)
if(JOINTD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Applied to every target of ours (not to third-party code).
add_library(jointd_warnings INTERFACE)
target_compile_options(jointd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${JOINTD_WERROR}>:-Werror>)
if(JOINTD_SANITIZE)
  # Without UBSan's vptr check: it reports spdlog's own logger and formatter objects, made inside
  # Debian's libspdlog.so, as of the wrong type when the first log call of a test process comes
  # from some paths (ControlServer.OutOfFileDescriptorsPausesAcceptingInsteadOfSpinning run alone):
  # a check across a library built without the sanitizer, not a fault of ours.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JOINTD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "JOINTD_FUZZ needs clang with libFuzzer (libclang-rt-14-dev): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything is instrumented for coverage and checked by ASan+UBSan (any UB aborts, so the
  # fuzzer reports it); only the fuzz targets link libFuzzer's main (jointd_fuzz_target).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The commit every program's --version names (src/app/version.hpp), as of configuring: a build
# tree configured from a clean clone says which commit it is; "unknown" without git or outside a
# checkout (a source tarball).
set(JOINTD_GIT_COMMIT unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_result
                  OUTPUT_VARIABLE git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_result EQUAL 0 AND NOT git_describe STREQUAL "")
    set(JOINTD_GIT_COMMIT ${git_describe})
  endif()
endif()
message(STATUS "jointd ${PROJECT_VERSION}, git ${JOINTD_GIT_COMMIT}")

# Where jointsim finds its plotting script (sim/run_output.hpp): JOINTD_DATA_DIR in the
# environment; else share/jointd beside the running executable's bin/ (wherever the tree was
# installed or unpacked, e.g. the .deb's /usr); else these two, the install prefix's data
# directory and the source tree (a jointsim run from the build tree).
set(JOINTD_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/scripts")
set(JOINTD_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/jointd")

# jointd_public_headers(TARGET BASE HEADER...): the HEADERs (paths relative to BASE, listed one by
# one: the installed API is what is named here, a new header is not in it until added) as TARGET's
# public file set. In the tree they are included as paths relative to BASE; installed, they are
# include/jointd/<the same path>, included as <jointd/control/controller.hpp>. The installed
# headers include each other as the tree does ("model/pendulum.hpp"), so include/jointd/ is on the
# installed interface too (the exported package, packaging/jointdConfig.cmake).
function(jointd_public_headers target base)
  list(TRANSFORM ARGN PREPEND ${base}/ OUTPUT_VARIABLE headers)
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${base} FILES ${headers})
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

enable_testing()
add_subdirectory(src)
add_subdirectory(hal)
add_subdirectory(hal/can)
add_subdirectory(hal/simdrive)

# The exported package (`find_package(jointd)`, component "dev"): jointd::control (model,
# trajectory, control), jointd::can (the CiA 402 master, with the joint-bus interface it
# implements, the CANopen codec and the SocketCAN socket) and jointd::can_codec (the codec and the
# socket alone), static libraries whose listed headers install under include/jointd/
# (`#include <jointd/control/controller.hpp>`, `#include <jointd/hal/can/pdo_map.hpp>`).
# The in-tree names: jointd_can is the codec, jointd_cia402_master the master.
# Position-independent, so that they can go into a shared library (a ros2_control plugin).
# tests/package/consumer builds against it. The .deb carries the runtime only (CPACK_INSTALL_CMAKE_PROJECTS).
set(jointd_exported jointd_util jointd_safety jointd_model jointd_trajectory jointd_control jointd_hal jointd_can
    jointd_cia402_master)
foreach(target IN LISTS jointd_exported)
  string(REGEX REPLACE "^jointd_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
endforeach()
set_target_properties(jointd_can PROPERTIES EXPORT_NAME can_codec)
set_target_properties(jointd_cia402_master PROPERTIES EXPORT_NAME can)
add_library(jointd::control ALIAS jointd_control)
add_library(jointd::can ALIAS jointd_cia402_master)
add_library(jointd::can_codec ALIAS jointd_can)
install(TARGETS ${jointd_exported} EXPORT jointdTargets COMPONENT dev
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/jointd)
set(jointd_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/jointd)
install(EXPORT jointdTargets NAMESPACE jointd:: DESTINATION ${jointd_cmake_dir} COMPONENT dev)
include(CMakePackageConfigHelpers)
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/jointdConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES packaging/jointdConfig.cmake ${PROJECT_BINARY_DIR}/jointdConfigVersion.cmake
        DESTINATION ${jointd_cmake_dir} COMPONENT dev)

add_subdirectory(tests)
if(JOINTD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The service: unit, its user, the CPU-latency udev rule, and the example config. The config
# goes where the unit's ExecStart looks for it, /etc/jointd, whatever the prefix (a relative
# SYSCONFDIR would put it in /usr/etc); the .deb marks it a conffile (packaging/conffiles).
set(JOINTD_CONFIG_DIR /etc/jointd CACHE PATH "Where the example config is installed (jointd.service reads /etc/jointd/jointd.yaml)")
install(FILES systemd/jointd.service DESTINATION lib/systemd/system)
install(FILES systemd/jointd.sysusers DESTINATION lib/sysusers.d RENAME jointd.conf)
install(FILES systemd/60-jointd-cpu-dma-latency.rules DESTINATION lib/udev/rules.d)
install(FILES config/jointd.yaml DESTINATION ${JOINTD_CONFIG_DIR})

# The .deb: `cpack -G DEB` in the build tree (scripts/check-package builds and checks it).
# Installed under /usr whatever CMAKE_INSTALL_PREFIX is: the unit names /usr/bin/jointd.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME jointd)
set(CPACK_PACKAGE_VENDOR "jointd")
set(CPACK_PACKAGE_CONTACT "jointd maintainers <jointd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time control loop for robot-arm joints (CiA 402 over SocketCAN)")
set(CPACK_PACKAGE_DESCRIPTION "jointd makes robot-arm joints follow trajectories: inverse-dynamics feedforward plus PD
 feedback on a fixed-rate SCHED_FIFO loop, torque to CANopen CiA 402 drives over SocketCAN, or to an
 in-process simulated plant. Includes jointctl (the service's command line), jointsim (the offline
 simulator) and jointd-simdrive (a simulated drive on a CAN interface).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The runtime component only: the headers, static libraries and CMake files of the exported package
# would belong in a -dev package, which we do not build.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};runtime;/")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# RelWithDebInfo binaries carry their debug info; the package does not.
set(CPACK_STRIP_FILES ON)
# systemd-sysusers (postinst) and the unit; without systemd the binaries still run.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS systemd)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/packaging/conffiles ${PROJECT_SOURCE_DIR}/packaging/postinst
    ${PROJECT_SOURCE_DIR}/packaging/prerm ${PROJECT_SOURCE_DIR}/packaging/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
