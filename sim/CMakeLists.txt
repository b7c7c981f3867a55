# mtpsim::sim: the experiment layer (config, the VWG frame loop, metrics, results) and the mtpsim CLI.
# The only place where tracking and display meet.
file(GLOB sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mtpsim_sim STATIC ${sim_sources})
add_library(mtpsim::sim ALIAS mtpsim_sim)
target_link_libraries(mtpsim_sim
  PUBLIC mtpsim::core mtpsim::tracking mtpsim::display mtpsim::metrics nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(mtpsim_sim PUBLIC MTPSIM_VERSION="${PROJECT_VERSION}")
mtpsim_warnings(mtpsim_sim)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(mtpsim ${app_sources})
target_link_libraries(mtpsim PRIVATE mtpsim::sim CLI11::CLI11)
mtpsim_warnings(mtpsim)
