# Tests mirror the source tree: tests/<top>/<layer>/ tests <top>/<layer>/.
add_subdirectory(localizer)
add_subdirectory(groundtruth)
add_subdirectory(evaluation)
