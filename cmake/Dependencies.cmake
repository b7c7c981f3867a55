# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them);
# nothing is vendored or downloaded.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
# The Kalman predictor's small fixed-size matrices (tracking/kalman_predictor.cpp) and the least
# squares of the render-time cost model (render/cost_model.cpp).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
# mtpsim sweep and merge: a sweep's results gathered in one database (sim/app/sweep_db.h).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
# render/: images through OpenImageIO, OBJ meshes through tinyobjloader. Debian 12's OpenImageIOConfig.cmake
# fails unless openimageio-tools is installed (its targets name /usr/bin/iconvert), so pkg-config it is.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(tinyobjloader REQUIRED)
# render/simplify.cpp: mesh simplification (edge collapse under quadric error). Debian's
# libmeshoptimizer-dev ships a CMake package (meshoptimizer::meshoptimizer), no pkg-config file.
find_package(meshoptimizer CONFIG REQUIRED)
if(MTPSIM_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()
