# A tiny project that uses an installed rkse through find_package (tested by ctest).
cmake_minimum_required(VERSION 3.25)
project(rkse_consumer LANGUAGES CXX)
find_package(rkse REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rkse::core rkse::design)
