# A downstream project: proves that find_package(omnilrf) works after `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(omnilrf_consumer LANGUAGES CXX)
find_package(omnilrf REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE omnilrf::world omnilrf::io)
