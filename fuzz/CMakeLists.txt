# libFuzzer targets (AWEFARM_FUZZ=ON, clang only; scripts/fuzz.sh builds and runs them).
add_executable(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE awefarm_io)
target_compile_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
