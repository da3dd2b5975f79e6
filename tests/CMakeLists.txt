include(GoogleTest)
# Every tests/<layer>/*_test.cpp becomes its own executable linked to awefarm_<layer>.
file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(_t IN LISTS _tests)
  awefarm_add_test(${_t})
endforeach()
