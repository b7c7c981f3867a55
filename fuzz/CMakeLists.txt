# libFuzzer targets, one per parser (configure with --preset fuzz; scripts/fuzz.sh builds and runs them).
# The libraries are built with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt);
# each target here links libFuzzer's main.
set(mtpsim_fuzz_targets)
function(mtpsim_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  mtpsim_warnings(${name})
  set(mtpsim_fuzz_targets ${mtpsim_fuzz_targets} ${name} PARENT_SCOPE)
endfunction()

mtpsim_fuzz_target(experiment_toml_fuzz mtpsim::app)
mtpsim_fuzz_target(nasrabadi_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(generic_csv_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(generic_json_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(libsurvive_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(euroc_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(canonical_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(usbmon_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(vive_hid_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(vive_config_fuzz mtpsim::traces mtpsim::hid)
mtpsim_fuzz_target(obj_fuzz mtpsim::render)

add_custom_target(mtpsim_fuzzers DEPENDS ${mtpsim_fuzz_targets})
