# sim/: the top of the graph, one library per folder (sim/core and sim/metrics have their own files):
#   mtpsim::pipeline  the stages wired together: the VWG loop's arrangements and the experiment run
#   mtpsim::config    experiments from strict TOML (toml++ stays inside)
#   mtpsim::app       results folders and the CLI's commands; the mtpsim executable is main.cpp
# The only place where tracking, display and render meet (the render-cost stage's raster_model kind asks
# render/cost_model.h for frame times).
file(GLOB pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
add_library(mtpsim_pipeline STATIC ${pipeline_sources})
add_library(mtpsim::pipeline ALIAS mtpsim_pipeline)
target_link_libraries(mtpsim_pipeline
  PUBLIC mtpsim::core mtpsim::tracking mtpsim::display mtpsim::metrics mtpsim::render
         nlohmann_json::nlohmann_json)
target_compile_definitions(mtpsim_pipeline PUBLIC MTPSIM_VERSION="${PROJECT_VERSION}")
mtpsim_warnings(mtpsim_pipeline)

file(GLOB config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/*.cpp)
add_library(mtpsim_config STATIC ${config_sources})
add_library(mtpsim::config ALIAS mtpsim_config)
target_link_libraries(mtpsim_config
  PUBLIC mtpsim::pipeline mtpsim::traces mtpsim::imu mtpsim::hid PRIVATE tomlplusplus::tomlplusplus)
mtpsim_warnings(mtpsim_config)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
list(FILTER app_sources EXCLUDE REGEX "/main\\.cpp$")
add_library(mtpsim_app STATIC ${app_sources})
add_library(mtpsim::app ALIAS mtpsim_app)
target_link_libraries(mtpsim_app PUBLIC mtpsim::config mtpsim::pipeline CLI11::CLI11 PRIVATE PkgConfig::SQLITE3)
# `mtpsim predict` and `mtpsim plot` draw with scripts/plot_*.py (or $MTPSIM_SCRIPTS_DIR's; an installed
# binary looks in share/mtpsim/scripts beside its folder first: sim/app/plot_python.h).
target_compile_definitions(mtpsim_app PRIVATE MTPSIM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
mtpsim_warnings(mtpsim_app)

add_executable(mtpsim ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
target_link_libraries(mtpsim PRIVATE mtpsim::app CLI11::CLI11)
mtpsim_warnings(mtpsim)
