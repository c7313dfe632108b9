# libFuzzer targets (docs/fuzzing.md): built by the `fuzz` preset (clang, -DRAILFLEX_FUZZ=ON),
# which compiles every library with -fsanitize=fuzzer-no-link,address,undefined.
set(railflex_fuzz_targets fuzz_case_toml fuzz_profile fuzz_modal_json fuzz_measured_csv
  fuzz_irregularity_csv fuzz_dr_table)
foreach(t IN LISTS railflex_fuzz_targets)
  add_executable(${t} ${t}.cpp)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${t} PRIVATE railflex_io railflex_model)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(railflex_fuzz DEPENDS ${railflex_fuzz_targets})
