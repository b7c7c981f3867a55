# mtpsim::display: panel timing, scanout orders, pixel switching, persistence, presentation (vsync,
# buffering, tearing), beam racing, compositor timing. Depends on sim's core only.
file(GLOB display_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mtpsim_display STATIC ${display_sources})
add_library(mtpsim::display ALIAS mtpsim_display)
target_link_libraries(mtpsim_display PUBLIC mtpsim::core)
mtpsim_warnings(mtpsim_display)
