# Benchmarks: plain executables (std::chrono, median of repetitions).
add_executable(ad_bench ad_bench.cpp)
target_link_libraries(ad_bench PRIVATE awefarm_ad)
target_compile_options(ad_bench PRIVATE -Wall -Wextra -Wpedantic)

find_package(OpenMP REQUIRED)
add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE awefarm_model OpenMP::OpenMP_CXX)
target_compile_options(model_bench PRIVATE -Wall -Wextra -Wpedantic)

# Local development drivers (untracked, see .gitignore).
include(${CMAKE_CURRENT_SOURCE_DIR}/dev.cmake OPTIONAL)
