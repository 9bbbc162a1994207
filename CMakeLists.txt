cmake_minimum_required(VERSION 3.25)
project(vl VERSION 0.1.0 LANGUAGES CXX)

# vl: video-based sub-metre camera localization. The folder graph is the
# dependency graph: every layer folder is one CMake library (see cmake/Vl.cmake).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VL_BUILD_TESTS "Build the unit tests" ON)
option(VL_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)
option(VL_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(VL_CHECK_HEADERS "Compile each public header alone (<library>_headers targets)" OFF)
set(VL_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wno-sign-compare)
if(VL_SANITIZE)
  add_compile_options(-fsanitize=${VL_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VL_SANITIZE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Vl)
include(VlDependencies)

add_subdirectory(localizer)
add_subdirectory(groundtruth)
add_subdirectory(evaluation)
vl_write_library_manifest(${PROJECT_BINARY_DIR}/vl_libraries.cmake)

if(VL_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
  add_test(NAME LibraryDependencies
           COMMAND ${CMAKE_COMMAND} -DMANIFEST=${PROJECT_BINARY_DIR}/vl_libraries.cmake
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/VlCheckLibraryDeps.cmake)
  set_tests_properties(LibraryDependencies PROPERTIES LABELS unit)
endif()
