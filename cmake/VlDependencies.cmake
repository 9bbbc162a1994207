# Every third-party dependency, found once. All come from Debian 12 packages
# (installed by ./vl.sh). Layers link the imported targets they need; OpenCV,
# FLANN and COLMAP types stay out of public headers so that most of the tree
# compiles without their headers.

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio features2d
             calib3d video flann highgui aruco)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(spdlog REQUIRED)
find_package(Ceres REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil
                  libswresample libswscale)
pkg_check_modules(FLANN REQUIRED IMPORTED_TARGET flann)
pkg_check_modules(LIBEXIF REQUIRED IMPORTED_TARGET libexif)
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/Config.h REQUIRED)
add_library(vl_geographiclib INTERFACE)
target_link_libraries(vl_geographiclib INTERFACE ${GEOGRAPHICLIB_LIBRARY})
target_include_directories(vl_geographiclib SYSTEM INTERFACE ${GEOGRAPHICLIB_INCLUDE_DIR})

# yaml-cpp 0.7's config exports a plain `yaml-cpp` target.
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(vl_cli11 INTERFACE)
  target_include_directories(vl_cli11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})
  add_library(CLI11::CLI11 ALIAS vl_cli11)
endif()

if(VL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(VL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
find_package(pugixml REQUIRED)
