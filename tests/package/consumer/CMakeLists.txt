# A project outside jointd's tree that embeds its control layer and CAN master through the
# installed package (tests/package/check-consumer builds it against a temporary prefix).
cmake_minimum_required(VERSION 3.25)
project(jointd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(jointd 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE jointd::control jointd::can)
