# mtpsim::tracking: head motion in (synthetic motions, recorded traces, HID headsets and their captures,
# IMU model, fusion). Depends on sim's core only; vendor libraries stay behind its own interfaces.
file(GLOB tracking_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mtpsim_tracking STATIC ${tracking_sources})
add_library(mtpsim::tracking ALIAS mtpsim_tracking)
target_link_libraries(mtpsim_tracking
  PUBLIC mtpsim::core
  PRIVATE ZLIB::ZLIB PkgConfig::HIDAPI PkgConfig::LIBUSB PkgConfig::PCAP nlohmann_json::nlohmann_json)
mtpsim_warnings(mtpsim_tracking)
