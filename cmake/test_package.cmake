# ctest script: install the build tree into a fresh temporary prefix, configure and build
# examples/cpp against it (find_package(railflex) only sees that prefix and the system), run the
# example on a shipped case, and import the installed Python module. Variables: BUILD_DIR
# SOURCE_DIR WORK_DIR GENERATOR LAUNCHER CXX PYTHON.
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f lib/cmake/railflex/railflexConfig.cmake lib/cmake/railflex/railflexConfigVersion.cmake
    lib/cmake/railflex/railflexTargets.cmake include/railflex/io/run_case.hpp bin/railflex)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()

set(configure ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/build -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX}
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(LAUNCHER)
  list(APPEND configure -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
step("configure examples/cpp" ${configure})
step("build examples/cpp" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step("run railflex_example" ${WORK_DIR}/build/railflex_example
  ${SOURCE_DIR}/cases/examples/rigid-irr1-300-model4.toml 0.05)
message("${step_output}")

# The installed Python package imports from the prefix (when the module was built).
set(site ${prefix}/lib/python3/dist-packages)
if(EXISTS ${site}/railflex/__init__.py AND PYTHON)
  step("import the installed railflex module" ${CMAKE_COMMAND} -E env PYTHONPATH=${site}
    ${PYTHON} -c "import railflex, sys; assert railflex.__file__.startswith(sys.argv[1]), railflex.__file__; print(railflex.__version__, railflex.schema()['title'])"
    ${site})
  message("${step_output}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
