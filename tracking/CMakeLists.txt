# tracking/: head motion in. One library per folder, all standing on sim's core only:
#   mtpsim::tracking  the motion-source and predictor interfaces, synthetic motion (this folder)
#   mtpsim::traces    recorded head traces in their datasets' own formats (traces/)
#   mtpsim::imu       the IMU model and orientation fusion (imu/)
#   mtpsim::hid       HID headsets through hidapi/libusb, and their usbmon captures (hid/)
# Vendor libraries stay inside the .cpp files, behind tracking's own interfaces.
file(GLOB tracking_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mtpsim_tracking STATIC ${tracking_sources})
add_library(mtpsim::tracking ALIAS mtpsim_tracking)
# Google Highway (as in render/ and sim/metrics/) for a constant turn's batch of nearby times
# (angle_addition.h): its lanes repeat the scalar loop's operations, so no FMA contraction there.
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
target_link_libraries(mtpsim_tracking PUBLIC mtpsim::core PRIVATE Eigen3::Eigen PkgConfig::HWY)
mtpsim_warnings(mtpsim_tracking)
set_source_files_properties(angle_addition.cpp angle_addition_simd.cpp PROPERTIES COMPILE_OPTIONS
                                                                                  "-ffp-contract=off")

file(GLOB traces_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/traces/*.cpp)
add_library(mtpsim_traces STATIC ${traces_sources})
add_library(mtpsim::traces ALIAS mtpsim_traces)
target_link_libraries(mtpsim_traces PUBLIC mtpsim::tracking PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
mtpsim_warnings(mtpsim_traces)

file(GLOB imu_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/imu/*.cpp)
add_library(mtpsim_imu STATIC ${imu_sources})
add_library(mtpsim::imu ALIAS mtpsim_imu)
target_link_libraries(mtpsim_imu PUBLIC mtpsim::tracking)
mtpsim_warnings(mtpsim_imu)

file(GLOB hid_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hid/*.cpp)
add_library(mtpsim_hid STATIC ${hid_sources})
add_library(mtpsim::hid ALIAS mtpsim_hid)
target_link_libraries(mtpsim_hid PUBLIC mtpsim::imu PRIVATE PkgConfig::HIDAPI PkgConfig::LIBUSB PkgConfig::PCAP ZLIB::ZLIB)
mtpsim_warnings(mtpsim_hid)
