# Benchmarks print figures; they are not tests. Each bench/<name>.cpp becomes
# railflex_bench_<name>; `scripts/bench.sh` builds and runs them all.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(railflex_bench_${name} ${src})
  target_link_libraries(railflex_bench_${name} PRIVATE railflex_model railflex_io
    railflex_solvers railflex_run railflex_warnings fmt::fmt)
  target_compile_definitions(railflex_bench_${name} PRIVATE
    RAILFLEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name STREQUAL "identification")
    target_link_libraries(railflex_bench_${name} PRIVATE railflex_identification)
  endif()
endforeach()
