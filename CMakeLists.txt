cmake_minimum_required(VERSION 3.22)
project(awefarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the GoogleTest suite" ON)
option(BUILD_BENCHMARKS "Build the benchmarks in bench/" ON)
option(BUILD_EXAMPLES "Build the examples in examples/" ON)
option(AWEFARM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AWEFARM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; implies coverage instrumentation)" OFF)

# Sanitizers and fuzzing instrument the whole library (a separate build directory:
# scripts/sanitize.sh). -fsanitize=fuzzer-no-link adds libFuzzer's coverage hooks to every object;
# only the fuzz targets link libFuzzer's main.
if(AWEFARM_SANITIZE OR AWEFARM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AWEFARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AWEFARM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AwefarmHelpers)

# --- dependencies: Debian packages only (scripts/setup.sh installs them) ---
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)

set(AWEFARM_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# --- the library: one static library per layer, data flows one way ---
# core -> ad -> physics -> model -> ocp -> solver -> study -> io
awefarm_add_layer(core PUBLIC_LIBS Eigen3::Eigen fmt::fmt Threads::Threads)
awefarm_add_layer(ad DEPS core)
awefarm_add_layer(physics DEPS ad PRIVATE_LIBS PkgConfig::TOMLPLUSPLUS)
include(EmbedData)
awefarm_embed_text(awefarm_physics ${AWEFARM_DATA_DIR}/aircraft/ap2.toml awefarm/physics/embedded_ap2_toml.hpp ap2_toml)
awefarm_add_layer(model DEPS physics)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS idas sunlinsoldense sunmatrixdense nvecserial)
awefarm_add_layer(sim DEPS model PRIVATE_LIBS SUNDIALS::idas SUNDIALS::sunlinsoldense
                  SUNDIALS::sunmatrixdense SUNDIALS::nvecserial)
awefarm_add_layer(ocp DEPS sim)
awefarm_add_layer(solver DEPS ocp PRIVATE_LIBS PkgConfig::IPOPT)
awefarm_add_layer(study DEPS solver)
awefarm_add_layer(io DEPS study PUBLIC_LIBS nlohmann_json::nlohmann_json
                  PRIVATE_LIBS PkgConfig::TOMLPLUSPLUS PkgConfig::PLPLOT)

# Point evaluations of the transcription run in parallel (OpenMP, part of GCC).
target_link_libraries(awefarm_ocp PUBLIC OpenMP::OpenMP_CXX)

add_library(awefarm INTERFACE)
target_link_libraries(awefarm INTERFACE awefarm_io)
add_library(awefarm::awefarm ALIAS awefarm)

add_subdirectory(apps/awefarm)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(AWEFARM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
