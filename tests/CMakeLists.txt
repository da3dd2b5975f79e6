include(GoogleTest)
# Every tests/<layer>/*_test.cpp becomes its own executable linked to awefarm_<layer>.
file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_t IN LISTS _tests)
  awefarm_add_test(${_t})
endforeach()

# The report's rendering test drives headless Chromium (scripts/setup.sh installs it) and reads
# PNGs with libpng.
find_program(AWEFARM_CHROMIUM NAMES chromium chromium-browser)
find_package(PNG REQUIRED)
if(TARGET io_report_render_test)
  target_link_libraries(io_report_render_test PRIVATE PNG::PNG)
  target_compile_definitions(io_report_render_test PRIVATE
                             AWEFARM_CHROMIUM="$<$<BOOL:${AWEFARM_CHROMIUM}>:${AWEFARM_CHROMIUM}>")
endif()
