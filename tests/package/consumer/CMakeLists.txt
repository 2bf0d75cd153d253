# A project outside jointd's tree that embeds its control layer and CAN master through the
# installed package (tests/package/check-consumer builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.25)
project(jointd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(jointd 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE jointd::control jointd::can)

# JOINTD_INCLUDE_DIR (the prefix's include/): one file that includes every installed header as
# <jointd/...>, so that a header which includes one that was not installed fails the build.
if(JOINTD_INCLUDE_DIR)
  file(GLOB_RECURSE installed RELATIVE ${JOINTD_INCLUDE_DIR} ${JOINTD_INCLUDE_DIR}/jointd/*.hpp)
  list(LENGTH installed count)
  if(count EQUAL 0)
    message(FATAL_ERROR "no headers under ${JOINTD_INCLUDE_DIR}/jointd")
  endif()
  set(all "")
  foreach(header IN LISTS installed)
    string(APPEND all "#include <${header}>\n")
  endforeach()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${all}int all_headers_count() { return ${count}; }\n")
  add_library(all_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
  target_link_libraries(all_headers PRIVATE jointd::control jointd::can)
  add_dependencies(consumer all_headers)
endif()
