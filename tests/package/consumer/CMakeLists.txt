# A stand-alone project that uses an installed swc exactly as the README tells users to.
cmake_minimum_required(VERSION 3.25)
project(swc_consumer LANGUAGES CXX)

find_package(swc 0.1 REQUIRED CONFIG)
message(STATUS "swc found: ${swc_DIR} (version ${swc_VERSION})")

add_executable(swc_consumer main.cc)
target_link_libraries(swc_consumer PRIVATE swc::swc)
