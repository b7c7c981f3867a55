# Benchmarks: each bench/*.cpp is one executable, always built optimised (-O2 at least), never a test.
# render_bench puts Mesa's llvmpipe beside the rasterizer when OSMesa is found (pkg-config osmesa,
# Debian's libosmesa6-dev); without it, it says "llvmpipe: not available". render_cost_bench fits the
# render-time cost model (render/cost_model.h); simplify_bench measures mesh simplification's curve.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mtpsim::app)
  if(name MATCHES "^(render_bench|render_cost_bench|simplify_bench)$")
    target_link_libraries(${name} PRIVATE mtpsim::render)
  endif()
  if(name STREQUAL "render_bench")
    if(OSMESA_FOUND)
      target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/llvmpipe/llvmpipe_frame.cpp)
      target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(${name} PRIVATE PkgConfig::OSMESA)
      target_compile_definitions(${name} PRIVATE MTPSIM_HAVE_OSMESA)
    else()
      message(STATUS "render_bench: OSMesa not found; llvmpipe is not measured")
    endif()
  endif()
  if(name STREQUAL "warp_bench")
    target_link_libraries(${name} PRIVATE mtpsim::render)  # the compositor passes of issue 11
    if(OSMESA_FOUND)  # the same passes through llvmpipe beside them
      target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/llvmpipe/llvmpipe_passes.cpp)
      target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(${name} PRIVATE PkgConfig::OSMESA)
      target_compile_definitions(${name} PRIVATE MTPSIM_HAVE_OSMESA)
    endif()
  endif()
  if(name STREQUAL "predict_bench")
    target_compile_definitions(${name} PRIVATE MTPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # finds ../shared
  endif()
  target_compile_options(${name} PRIVATE -O2)
  mtpsim_warnings(${name})
endforeach()
