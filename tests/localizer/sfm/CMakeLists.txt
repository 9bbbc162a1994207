vl_test(sfm_test SOURCES sfm_test.cc two_view_consistency_test.cc colmap_commands_test.cc
  LIBS vl_sfm SQLite::SQLite3)

vl_test(kitti_sfm_test
  SOURCES kitti_sfm_test.cc
  LIBS vl_sfm ${OpenCV_LIBS}
  LABELS slow)
# vl_test's 600 s timeout is short for SfM on a shared 2-core machine: raise
# it after discovery.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kitti_sfm_labels.cmake
     "set_tests_properties(KittiSfm.Sequence07EvenFrames PROPERTIES LABELS slow TIMEOUT 1500)\n"
     # The forward walk's mapper retries its initial pair (low parallax).
     "set_tests_properties(ColmapMapper.ReconstructsForwardWalk PROPERTIES LABELS slow)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/kitti_sfm_labels.cmake)
