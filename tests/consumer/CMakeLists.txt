# A project outside the awefarm tree that uses the installed package (find_package(awefarm)):
# configured and built against a staging install by the ctest `install_consumer`
# (tests/CMakeLists.txt), then run.
cmake_minimum_required(VERSION 3.22)
project(awefarm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(awefarm 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE awefarm::awefarm)
