# The railflex Python module (pybind11, built when Debian's pybind11-dev is found) and the Python
# tests, run by Debian's interpreter (docs/library.md). The module is the package
# ${CMAKE_BINARY_DIR}/python/railflex: PYTHONPATH=build/release/python /usr/bin/python3.
set(RAILFLEX_PYTHON /usr/bin/python3 CACHE FILEPATH
  "Python interpreter of the module and its tests (Debian's, which has numpy and jsonschema)")
if(NOT EXISTS ${RAILFLEX_PYTHON})
  message(STATUS "railflex: no ${RAILFLEX_PYTHON}: Python module and tests not built")
  return()
endif()

set(python_package_dir ${CMAKE_CURRENT_BINARY_DIR}/railflex)
set(Python_EXECUTABLE ${RAILFLEX_PYTHON})
set(PYBIND11_FINDPYTHON ON)
if(RAILFLEX_PYTHON_MODULE)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  pybind11_add_module(railflex_python MODULE NO_EXTRAS module.cpp)
  set_target_properties(railflex_python PROPERTIES OUTPUT_NAME _core
    LIBRARY_OUTPUT_DIRECTORY ${python_package_dir})
  target_compile_definitions(railflex_python PRIVATE
    RAILFLEX_VERSION="${PROJECT_VERSION}" RAILFLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(railflex_python PRIVATE railflex_run railflex_warnings)
  file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/railflex/*.py)
  foreach(src IN LISTS python_sources)
    get_filename_component(name ${src} NAME)
    configure_file(${src} ${python_package_dir}/${name} COPYONLY)
  endforeach()
  set(RAILFLEX_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the railflex Python package, relative to the prefix")
  install(TARGETS railflex_python LIBRARY DESTINATION ${RAILFLEX_PYTHON_INSTALL_DIR}/railflex)
  install(FILES ${python_sources} DESTINATION ${RAILFLEX_PYTHON_INSTALL_DIR}/railflex)
elseif(RAILFLEX_PYTHON_MODULE)
  message(STATUS "railflex: pybind11 not found (Debian: python3-pybind11): no Python module")
endif()

if(RAILFLEX_BUILD_TESTS)
  set(test_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "RAILFLEX_CLI=$<TARGET_FILE:railflex>"
    "RAILFLEX_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1")
  # The schema test needs only the CLI (and python3-jsonschema); the others the module.
  set(python_tests schema)
  if(pybind11_FOUND)
    list(APPEND python_tests module cli_equivalence examples)
  endif()
  foreach(t IN LISTS python_tests)
    add_test(NAME "python: ${t}"
      COMMAND ${RAILFLEX_PYTHON} -m unittest -v test_${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties("python: ${t}" PROPERTIES ENVIRONMENT "${test_env}" TIMEOUT 300)
  endforeach()
endif()
