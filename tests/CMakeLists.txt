# Catch2 2.13 tests, registered one test case per ctest test. Tags per folder: [core] [pipeline] [config] [app] [display]
# [tracking] [metrics] [render] [cli]. Tests that need ../shared find it through MTPSIM_SHARED_DIR or next
# to the source tree.
include(Catch)

add_library(mtpsim_test_main STATIC test_main.cpp test_support.cpp)
target_link_libraries(mtpsim_test_main PUBLIC Catch2::Catch2 mtpsim::core)
target_include_directories(mtpsim_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mtpsim_test_main PUBLIC
  MTPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MTPSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")

# One test executable per folder under tests/ (tests/core -> test_core), from every .cpp in it.
function(mtpsim_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  # ctest's test list is a CMake list: a ';' or an unclosed '[' in a test name splits or merges names,
  # and the test then "passes" while running nothing. Refuse such names here.
  foreach(src ${sources})
    file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"([^\"]*;|[^\"]*\\[[^]\"]*\")")
    if(bad_names)
      message(FATAL_ERROR "${src}: test names must not contain ';' or an unclosed '[': ${bad_names}")
    endif()
    # A name starting with '-' reaches the test binary as an option, and the test never runs.
    file(STRINGS ${src} dash_names REGEX "TEST_CASE\\(\"-")
    if(dash_names)
      message(FATAL_ERROR "${src}: test names must not start with '-': ${dash_names}")
    endif()
  endforeach()
  set(name test_${folder})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE mtpsim_test_main ${ARGN})
  mtpsim_warnings(${name})
  catch_discover_tests(${name} TEST_PREFIX "${folder}: " PROPERTIES TIMEOUT 300
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

mtpsim_test_folder(core mtpsim::core)
mtpsim_test_folder(tracking mtpsim::traces mtpsim::imu mtpsim::hid)
mtpsim_test_folder(display mtpsim::display)
mtpsim_test_folder(metrics mtpsim::metrics)
mtpsim_test_folder(render mtpsim::render)
mtpsim_test_folder(pipeline mtpsim::pipeline)
mtpsim_test_folder(config mtpsim::app)
mtpsim_test_folder(app mtpsim::app PkgConfig::SQLITE3)

# The timeline's checker (tests/app/check_timeline.py, written apart from sim/pipeline/timeline.cpp) runs
# under the system's Python, found at configure time; one test per arrangement, over a window of 0.1 s.
find_program(MTPSIM_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(MTPSIM_TEST_PYTHON)
  foreach(config quickstart late_warp beam_racing vsync_off)
    add_test(NAME "app: the timeline of experiments/${config}.toml keeps the trace-event format and matches frames.csv"
             COMMAND ${MTPSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/app/check_timeline.py $<TARGET_FILE:mtpsim>
                     ${PROJECT_SOURCE_DIR}/experiments/${config}.toml 1,1.1
                     ${CMAKE_CURRENT_BINARY_DIR}/scratch/timeline_${config}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties("app: the timeline of experiments/${config}.toml keeps the trace-event format and matches frames.csv"
                         PROPERTIES TIMEOUT 300)
  endforeach()
  # The plots (scripts/plot_results.py) against the results they were drawn from; skipped (77) without
  # matplotlib. predict's plot is checked on a public trace where ../shared is present.
  set(plots_test "app: mtpsim run --plot and predict --plot draw every plot from the results' own series")
  add_test(NAME "${plots_test}"
           COMMAND ${MTPSIM_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/app/check_plots.py $<TARGET_FILE:mtpsim>
                   ${CMAKE_CURRENT_BINARY_DIR}/scratch/plots
                   ${PROJECT_SOURCE_DIR}/../shared/traces/public/nasrabadi2019/Traces/0EUCC2/0EUCC2_4.csv
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties("${plots_test}" PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
else()
  message(STATUS "python3 not found in /usr/bin: the timeline checker's tests are not registered")
endif()
