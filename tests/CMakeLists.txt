find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main, compiled once.
add_library(railflex_catch_main STATIC support/catch_main.cpp)
target_link_libraries(railflex_catch_main PUBLIC Catch2::Catch2)
target_include_directories(railflex_catch_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # tests/support/*.hpp

# Reusable test problems with known answers (tests/problems/).
file(GLOB problem_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/problems/*.cpp)
if(problem_srcs)
  add_library(railflex_test_problems STATIC ${problem_srcs})
  target_link_libraries(railflex_test_problems PUBLIC railflex_model PRIVATE railflex_warnings)
else()
  add_library(railflex_test_problems INTERFACE)
  target_link_libraries(railflex_test_problems INTERFACE railflex_model)
endif()
target_include_directories(railflex_test_problems INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/problems)

# One test executable per source folder: tests/model/contact -> railflex_tests_model_contact.
# Each registers its visible tests, and its [slow] tests under the ctest label "slow"
# (excluded by the README's test command).
file(GLOB_RECURSE test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(test_dirs "")
foreach(src IN LISTS test_srcs)
  get_filename_component(dir ${src} DIRECTORY)
  list(APPEND test_dirs ${dir})
endforeach()
list(REMOVE_DUPLICATES test_dirs)

foreach(dir IN LISTS test_dirs)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  string(REPLACE "/" "_" suffix ${rel})
  set(exe railflex_tests_${suffix})
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  add_executable(${exe} ${srcs})
  target_link_libraries(${exe} PRIVATE railflex_catch_main railflex_test_problems
    railflex_model railflex_io railflex_solvers railflex_run railflex_identification railflex_study
    railflex_warnings)
  target_compile_definitions(${exe} PRIVATE
    RAILFLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RAILFLEX_CLI="$<TARGET_FILE:railflex>")
  add_dependencies(${exe} railflex)
  # Every test has a time limit (a hung test fails instead of stalling CI).
  catch_discover_tests(${exe} TEST_PREFIX "${rel}: " WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES TIMEOUT 600)
  # Register the [slow] tests only where a source has them (re-checked whenever a test
  # source changes, since the test sources are configure dependencies).
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${srcs})
  set(has_slow FALSE)
  foreach(src IN LISTS srcs)
    # ctest splits a discovered name at ';': such a test would never run and pass unseen.
    file(STRINGS ${src} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(semicolon_names)
      message(FATAL_ERROR "${src}: a TEST_CASE name contains ';' (ctest would not run it)")
    endif()
    file(STRINGS ${src} slow_lines REGEX "\\[slow\\]")
    if(slow_lines)
      set(has_slow TRUE)
    endif()
  endforeach()
  if(has_slow)
    catch_discover_tests(${exe} TEST_SPEC "[slow]" TEST_PREFIX "slow ${rel}: "
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES LABELS slow TIMEOUT 7200)
  endif()
endforeach()
