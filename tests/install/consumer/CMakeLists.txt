# A project outside steadyhand that uses its installed package (tests/install).
cmake_minimum_required(VERSION 3.25)
project(steadyhand_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(steadyhand 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE steadyhand::engine)
target_compile_definitions(consumer PRIVATE CONSUMER_ASSETS_DIR="${steadyhand_ASSETS_DIR}")
