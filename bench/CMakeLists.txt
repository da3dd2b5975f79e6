# Benchmarks: plain executables (std::chrono, median of repetitions).
add_executable(ad_bench ad_bench.cpp)
target_link_libraries(ad_bench PRIVATE awefarm_ad)
target_compile_options(ad_bench PRIVATE -Wall -Wextra -Wpedantic)

find_package(OpenMP REQUIRED)
add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE awefarm_model OpenMP::OpenMP_CXX)
target_compile_options(model_bench PRIVATE -Wall -Wextra -Wpedantic)

# Scratch driver for development runs of the homotopy (not a benchmark of record).
if(EXISTS /tmp/drv.cpp)
  add_executable(dev_driver /tmp/drv.cpp)
  target_link_libraries(dev_driver PRIVATE awefarm_solver)
endif()
