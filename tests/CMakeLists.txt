# Tests mirror the source tree: tests/<top>/<layer>/ tests <top>/<layer>/.
# Where the checkout and the build are (build_paths.h), in a source written
# per build so that test objects hold no absolute paths.
configure_file(localizer/base/build_paths.cc.in
               ${CMAKE_CURRENT_BINARY_DIR}/localizer/base/build_paths.cc @ONLY)
add_library(vl_test_paths STATIC
            ${CMAKE_CURRENT_BINARY_DIR}/localizer/base/build_paths.cc)
target_include_directories(vl_test_paths PUBLIC ${PROJECT_SOURCE_DIR})

add_subdirectory(localizer)
add_subdirectory(groundtruth)
add_subdirectory(evaluation)
