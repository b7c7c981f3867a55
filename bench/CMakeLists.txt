# Benchmarks: each bench/*.cpp is one executable, always built optimised (-O2 at least), never a test.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mtpsim::sim)
  target_compile_options(${name} PRIVATE -O2)
  mtpsim_warnings(${name})
endforeach()
