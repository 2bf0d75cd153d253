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
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(GTest REQUIRED)
if(JOINTD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Applied to every target of ours (not to third-party code).
add_library(jointd_warnings INTERFACE)
target_compile_options(jointd_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${JOINTD_WERROR}>:-Werror>)
if(JOINTD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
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

# Where jointsim finds its plotting script: the source tree when run from the build tree,
# the data directory once installed (JOINTD_DATA_DIR in the environment overrides both).
set(JOINTD_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/scripts")
set(JOINTD_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/jointd")

enable_testing()
add_subdirectory(src)
add_subdirectory(hal)
add_subdirectory(hal/can)
add_subdirectory(hal/simdrive)

add_subdirectory(tests)
if(JOINTD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The service: unit, its user, the CPU-latency udev rule, and the example config (never
# overwritten by packaging, see issue 7). With CMAKE_INSTALL_PREFIX=/usr, SYSCONFDIR is /etc.
install(FILES systemd/jointd.service DESTINATION lib/systemd/system)
install(FILES systemd/jointd.sysusers DESTINATION lib/sysusers.d RENAME jointd.conf)
install(FILES systemd/60-jointd-cpu-dma-latency.rules DESTINATION lib/udev/rules.d)
install(FILES config/jointd.yaml DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/jointd)
