cmake_minimum_required(VERSION 3.25)
project(railflex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAILFLEX_BUILD_TESTS "Build the Catch2 test suite" ON)
option(RAILFLEX_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Off in the asan preset: the Python module would be loaded by /usr/bin/python3, which is not
# built with the sanitizers (the ASan runtime must come first in a process), and the package test
# links examples/cpp against the installed libraries without the sanitizer runtime. The release
# suite runs both.
option(RAILFLEX_PYTHON_MODULE "Build the Python module (pybind11) and its tests" ON)
option(RAILFLEX_PACKAGE_TEST "Test the installed CMake package (ctest)" ON)
# libFuzzer targets in fuzz/ (clang only; the `fuzz` preset, docs/fuzzing.md).
option(RAILFLEX_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

# Debian 12 packages (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
# solvers/ is written against the SUNDIALS 6 API (SUNDIALS 7 changed the error handling, the
# index/real types and SUNContext_Create): find_package(SUNDIALS 6.4) would also take a 7.x.
if(NOT SUNDIALS_VERSION VERSION_GREATER_EQUAL 6.4 OR NOT SUNDIALS_VERSION VERSION_LESS 7)
  message(FATAL_ERROR "railflex needs SUNDIALS 6.x (6.4 or later 6.x), found ${SUNDIALS_VERSION} "
    "at ${SUNDIALS_DIR}: install SUNDIALS 6 (Debian 12: libsundials-dev) or point SUNDIALS_DIR "
    "at a SUNDIALS 6 installation")
endif()
find_package(Ceres 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Spectra 1.0 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

# Warnings for our own targets only.
add_library(railflex_warnings INTERFACE)
target_compile_options(railflex_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wconversion -Wno-sign-conversion)

# The static libraries are position independent so that they link into the Python module and
# into a user's shared libraries (docs/library.md); no semantic interposition, so that the code
# is the same as without -fPIC (GCC inlines and clones within the library as in an executable).
function(railflex_pic name)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${name} PRIVATE -fno-semantic-interposition)
endfunction()

# Collects the sources below DIR (recursively) so that independent components
# can be added without touching shared build files.
function(railflex_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)  # a layer with nothing in it yet still links like a library
    set(srcs ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
    file(WRITE ${srcs} "// ${dir}/ has no sources yet\n")
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:railflex_warnings>)
  railflex_pic(${name})
endfunction()

# model/: physics, plain C++ and Eigen; no SUNDIALS, Ceres or files.
railflex_library(railflex_model model)
target_link_libraries(railflex_model PUBLIC Eigen3::Eigen Spectra::Spectra)

# io/: file formats (profiles, TOML cases, modal JSON, CSV), atomic writes.
railflex_library(railflex_io io)
target_compile_definitions(railflex_io PRIVATE RAILFLEX_IO_VERSION="${PROJECT_VERSION}")
target_link_libraries(railflex_io PUBLIC railflex_model tomlplusplus::tomlplusplus
  fmt::fmt nlohmann_json::nlohmann_json)

# solvers/: SUNDIALS, odeint and the classic schemes; sees only DaeSystem.
railflex_library(railflex_solvers solvers)
target_link_libraries(railflex_solvers PUBLIC railflex_model fmt::fmt
  SUNDIALS::idas_shared SUNDIALS::cvode_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsolklu_shared
  SUNDIALS::sunlinsoldense_shared Boost::boost klu)

# Boost 1.74 uBLAS (odeint's rosenbrock4) uses std::allocator::construct, removed in
# C++20: this one file is compiled as C++17 (solvers/rosenbrock4_core.hpp).
set_source_files_properties(solvers/rosenbrock4_core.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

# identification/: Ceres problems over named parameters.
# Simulation driver: case -> integrator -> output files (needs both io and solvers).
railflex_library(railflex_run run)
target_link_libraries(railflex_run PUBLIC railflex_io railflex_solvers)

railflex_library(railflex_identification identification)
target_link_libraries(railflex_identification PUBLIC railflex_run Ceres::ceres)

# study/: drivers of many runs (work-precision comparisons, sweeps, references) over the run driver.
railflex_library(railflex_study study)
target_link_libraries(railflex_study PUBLIC railflex_run)

# Optional MPI: `mpirun -n N railflex sweep` (docs/sweep.md). Only study/sweep_mpi.cpp sees MPI:
# it is taken out of railflex_study into its own target, built when Debian's libopenmpi-dev is
# present; RAILFLEX_SWEEP_MPI tells the CLI and the tests that it is there.
get_target_property(study_srcs railflex_study SOURCES)
list(FILTER study_srcs EXCLUDE REGEX "/study/sweep_mpi\\.cpp$")
set_target_properties(railflex_study PROPERTIES SOURCES "${study_srcs}")
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(railflex_study_mpi STATIC study/sweep_mpi.cpp)
  target_link_libraries(railflex_study_mpi PUBLIC railflex_study MPI::MPI_CXX
    PRIVATE $<BUILD_INTERFACE:railflex_warnings>)
  railflex_pic(railflex_study_mpi)
  target_compile_definitions(railflex_study INTERFACE RAILFLEX_SWEEP_MPI=1
    RAILFLEX_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# cli/: the railflex executable; every command registers itself (cli/command.hpp).
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(railflex ${cli_srcs})
target_include_directories(railflex PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(railflex PRIVATE
  RAILFLEX_VERSION="${PROJECT_VERSION}"
  RAILFLEX_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(railflex PRIVATE railflex_warnings railflex_model railflex_io
  railflex_solvers railflex_run railflex_identification railflex_study CLI11::CLI11 fmt::fmt)
if(TARGET railflex_study_mpi)
  target_link_libraries(railflex PRIVATE railflex_study_mpi)
endif()

if(RAILFLEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module (built when pybind11 is found) and the Python tests (docs/library.md).
add_subdirectory(python)
# Install rules and the CMake package railflex (find_package(railflex), docs/library.md).
include(cmake/railflexPackage.cmake)
if(RAILFLEX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RAILFLEX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAILFLEX_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  add_subdirectory(fuzz)
endif()
