# mtpsim::render: a software rasterizer and a ray caster that checks it (issue 10). Depends on sim's
# core only (never on tracking/ or display/); OpenImageIO and tinyobjloader stay inside its .cpp files.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mtpsim_render STATIC ${render_sources})
add_library(mtpsim::render ALIAS mtpsim_render)
target_link_libraries(mtpsim_render PUBLIC mtpsim::core PRIVATE PkgConfig::OIIO tinyobjloader::tinyobjloader Threads::Threads)
mtpsim_warnings(mtpsim_render)
