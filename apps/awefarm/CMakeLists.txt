file(GLOB _app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(awefarm_cli ${_app_srcs})
set_target_properties(awefarm_cli PROPERTIES OUTPUT_NAME awefarm RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# table and pareto solve cases on several threads: serialise MUMPS calls only (CMakeLists.txt).
target_link_libraries(awefarm_cli PRIVATE awefarm::awefarm awefarm::mumps_serialised CLI11::CLI11)
target_compile_options(awefarm_cli PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(awefarm_cli PRIVATE AWEFARM_VERSION="${PROJECT_VERSION}")
install(TARGETS awefarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
