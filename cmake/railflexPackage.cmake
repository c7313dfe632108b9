# Install rules of the railflex package (docs/library.md): headers under include/railflex/, the
# static libraries, the railflex executable, and a CMake package (railflexConfig.cmake, its version
# file and the exported targets railflex::model, io, solvers, run, study, identification).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(RAILFLEX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/railflex)
set(railflex_package_targets railflex_model railflex_io railflex_solvers railflex_run
  railflex_identification railflex_study)
set(RAILFLEX_PACKAGE_MPI 0)
if(TARGET railflex_study_mpi)
  list(APPEND railflex_package_targets railflex_study_mpi)
  set(RAILFLEX_PACKAGE_MPI 1)
endif()
foreach(t IN LISTS railflex_package_targets)
  string(REGEX REPLACE "^railflex_" "" export_name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${export_name})
  add_library(railflex::${export_name} ALIAS ${t})
  # The headers include each other from the layer down ("model/...", "io/..."): include/railflex
  # is on the path, and include/ for <railflex/...> in a consumer's code.
  target_include_directories(${t} INTERFACE
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/railflex>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()

install(TARGETS ${railflex_package_targets} EXPORT railflexTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS railflex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY model io solvers run study identification
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/railflex
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT railflexTargets NAMESPACE railflex:: DESTINATION ${RAILFLEX_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/railflexConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/railflexConfig.cmake
  INSTALL_DESTINATION ${RAILFLEX_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API (docs/library.md, "Stability").
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/railflexConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/railflexConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/railflexConfigVersion.cmake
  DESTINATION ${RAILFLEX_INSTALL_CMAKEDIR})

# Test: install into a temporary prefix, build examples/cpp against it with find_package(railflex)
# and run it (cmake/test_package.cmake).
if(RAILFLEX_BUILD_TESTS AND RAILFLEX_PACKAGE_TEST)
  add_test(NAME "package: install, find_package(railflex), build and run examples/cpp"
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test
      -DGENERATOR=${CMAKE_GENERATOR}
      -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DCXX=${CMAKE_CXX_COMPILER}
      -DPYTHON=${RAILFLEX_PYTHON}
      -P ${CMAKE_CURRENT_LIST_DIR}/test_package.cmake)
  set_tests_properties("package: install, find_package(railflex), build and run examples/cpp"
    PROPERTIES TIMEOUT 300 RUN_SERIAL FALSE)
endif()
