# awefarm_add_layer(<layer> [DEPS <lower layers>...] [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Builds src/<layer>/*.cpp into the static library awefarm_<layer> (public headers in
# include/awefarm/<layer>/). A layer links only the layers below it, so the one-way data flow of
# the architecture is enforced by the linker. A layer with no sources yet is an INTERFACE library.
function(awefarm_add_layer layer)
  cmake_parse_arguments(L "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.cpp)
  set(_deps ${L_PUBLIC_LIBS})
  foreach(_d IN LISTS L_DEPS)
    list(APPEND _deps awefarm_${_d})
  endforeach()
  if(_srcs)
    add_library(awefarm_${layer} STATIC ${_srcs})
    target_include_directories(
      awefarm_${layer} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
      PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(awefarm_${layer} PUBLIC ${_deps} PRIVATE ${L_PRIVATE_LIBS})
    target_compile_options(awefarm_${layer} PRIVATE -Wall -Wextra -Wpedantic)
    target_compile_definitions(awefarm_${layer} PRIVATE AWEFARM_DATA_DIR="${AWEFARM_DATA_DIR}")
  else()
    add_library(awefarm_${layer} INTERFACE)
    target_include_directories(
      awefarm_${layer} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(awefarm_${layer} INTERFACE ${_deps})
  endif()
  set_property(GLOBAL APPEND PROPERTY AWEFARM_LAYERS awefarm_${layer})
endfunction()

# awefarm_add_test(<file.cpp> [LAYER <layer>] [NAME <name>] [LABELS <labels>...])
# One GoogleTest executable per test file; the test name is <layer>_<file stem> unless NAME is
# given (to build one file twice with different links). ctest labels: the layer and LABELS.
function(awefarm_add_test file)
  cmake_parse_arguments(T "" "LAYER;NAME" "LABELS" ${ARGN})
  get_filename_component(_stem ${file} NAME_WE)
  get_filename_component(_dir ${file} DIRECTORY)
  get_filename_component(_layer ${_dir} NAME)
  if(T_LAYER)
    set(_layer ${T_LAYER})
  endif()
  set(_name ${_layer}_${_stem})
  if(T_NAME)
    set(_name ${T_NAME})
  endif()
  add_executable(${_name} ${file})
  if(TARGET awefarm_${_layer})
    target_link_libraries(${_name} PRIVATE awefarm_${_layer} GTest::gtest GTest::gtest_main)
  else()  # tests/apps: end-to-end tests of the CLI binary
    target_link_libraries(${_name} PRIVATE awefarm GTest::gtest GTest::gtest_main)
    add_dependencies(${_name} awefarm_cli)
  endif()
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${_name} PRIVATE AWEFARM_DATA_DIR="${AWEFARM_DATA_DIR}"
                                              AWEFARM_CLI="$<TARGET_FILE:awefarm_cli>"
                                              AWEFARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${_name} TEST_PREFIX "${_name}." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${_layer})
  if(T_LABELS)
    # gtest_discover_tests cannot pass a list-valued property (CMake 3.25 drops the escaping):
    # a ctest include file, read after the discovered tests, sets the full label list.
    set(_labels_file ${CMAKE_CURRENT_BINARY_DIR}/${_name}_labels.cmake)
    file(WRITE ${_labels_file}
         "foreach(_t IN LISTS ${_name}_TESTS)\n"
         "  set_tests_properties(\"\${_t}\" PROPERTIES LABELS \"${_layer};${T_LABELS}\")\n"
         "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_labels_file})
  endif()
endfunction()
