# The Python package `awefarm` (docs/python.md): the extension module awefarm._core (pybind11,
# src/bind_*.cpp, one per package module) on the C++ library, and the pure-Python part
# (awefarm/*.py: argument conversion only; type stubs).
# Built into <build>/python/awefarm/, importable with PYTHONPATH=<build>/python; installed by
# `cmake --install` into AWEFARM_PYTHON_INSTALL_DIR (relative to the prefix).

file(GLOB _bind_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(awefarm_python MODULE ${_bind_sources})
set_target_properties(awefarm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/awefarm)
# Python threads run solves concurrently: the module opts in to the serialised MUMPS calls
# (awefarm::mumps_serialised, docs/solver.md "Threads").
target_link_libraries(awefarm_python PRIVATE awefarm::awefarm awefarm::mumps_serialised
                      PkgConfig::TOMLPLUSPLUS Python3::NumPy)
target_compile_options(awefarm_python PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(awefarm_python PRIVATE AWEFARM_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied next to the module at build time (edits are picked up by a build).
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/awefarm/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/awefarm/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/awefarm/py.typed)
set(_py_copies)
foreach(_f IN LISTS _py_files)
  get_filename_component(_n ${_f} NAME)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/awefarm/${_n}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_f}
                             ${CMAKE_CURRENT_BINARY_DIR}/awefarm/${_n}
                     DEPENDS ${_f} VERBATIM)
  list(APPEND _py_copies ${CMAKE_CURRENT_BINARY_DIR}/awefarm/${_n})
endforeach()
add_custom_target(awefarm_python_files ALL DEPENDS ${_py_copies})
add_dependencies(awefarm_python awefarm_python_files)

# Install location: the interpreter's own layout relative to the prefix (Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages for prefix /usr/local).
if(NOT AWEFARM_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import sysconfig as s; d = s.get_default_scheme(); local = d == 'posix_local'; p = s.get_path('platlib', 'posix_prefix' if local else d, vars={'platbase': '@P@', 'base': '@P@'}); p = p.replace('site-packages', 'dist-packages') if local else p; print(p.replace('@P@/', ''))"
    OUTPUT_VARIABLE _py_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _py_rc)
  if(NOT _py_rc EQUAL 0 OR _py_dir STREQUAL "")
    set(_py_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
  endif()
  set(AWEFARM_PYTHON_INSTALL_DIR ${_py_dir} CACHE PATH
      "Where `cmake --install` puts the Python package (relative to CMAKE_INSTALL_PREFIX)")
endif()
install(TARGETS awefarm_python LIBRARY DESTINATION ${AWEFARM_PYTHON_INSTALL_DIR}/awefarm)
install(FILES ${_py_files} DESTINATION ${AWEFARM_PYTHON_INSTALL_DIR}/awefarm)

# pytest from ctest (tests/python/): the whole Python suite as one ctest test. Every non-zero exit
# fails it, including 5 (no tests collected: a suite that finds nothing is broken) and a missing
# pytest (scripts/setup.sh installs python3-pytest).
if(BUILD_TESTING)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_pytest PROPERTIES
    LABELS "python"
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;AWEFARM_SOURCE_DIR=${PROJECT_SOURCE_DIR};AWEFARM_BUILD_DIR=${PROJECT_BINARY_DIR}"
    TIMEOUT 900)

  # The examples on coarse grids (their figures need python3-matplotlib; without it they solve
  # and print only). Each a full batch of solves: labelled slow.
  set(_example_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;OPENBLAS_NUM_THREADS=1")
  add_test(NAME python_example_case_b
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/case_b.py --intervals 8
                   --radii 1 --jobs 2 --out ${CMAKE_CURRENT_BINARY_DIR}/examples/case_b)
  add_test(NAME python_example_powercurve
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/powercurve.py
                   --intervals 8 --speeds 7:8:1
                   --out ${CMAKE_CURRENT_BINARY_DIR}/examples/powercurve)
  # Each run starts from an empty folder: an earlier run's folders (another scenario text after a
  # change) would be refused as a resume of another sweep.
  add_test(NAME python_examples_clean
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/examples)
  set_tests_properties(python_examples_clean PROPERTIES FIXTURES_SETUP python_examples)
  set_tests_properties(python_example_case_b python_example_powercurve PROPERTIES
    LABELS "python;slow" ENVIRONMENT "${_example_env}" TIMEOUT 900
    FIXTURES_REQUIRED python_examples)
  # The notebook, executed where Debian's nbconvert and matplotlib are installed (not by
  # scripts/setup.sh: python3-nbconvert and python3-matplotlib pull in ~90 packages).
  find_program(AWEFARM_JUPYTER jupyter)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, matplotlib, ipykernel"
                  RESULT_VARIABLE _nb_rc OUTPUT_QUIET ERROR_QUIET)
  if(AWEFARM_JUPYTER AND _nb_rc EQUAL 0)
    add_test(NAME python_example_notebook
             COMMAND ${AWEFARM_JUPYTER} nbconvert --to notebook --execute
                     --output-dir ${CMAKE_CURRENT_BINARY_DIR}/examples
                     ${PROJECT_SOURCE_DIR}/examples/case_b.ipynb)
    set_tests_properties(python_example_notebook PROPERTIES
      LABELS "python;slow" TIMEOUT 900
      ENVIRONMENT "${_example_env};AWEFARM_EXAMPLE_INTERVALS=8;AWEFARM_EXAMPLE_RADII=1")
  else()
    message(STATUS "examples/case_b.ipynb is not executed by ctest (needs jupyter nbconvert, "
                   "matplotlib and ipykernel: python3-nbconvert python3-matplotlib python3-ipykernel)")
  endif()
endif()
