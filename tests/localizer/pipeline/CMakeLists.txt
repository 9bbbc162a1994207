# Tens of SIFT extractions per case: slow under sanitizers.
vl_test(pipeline_test
  SOURCES localizer_test.cc
  LIBS vl_pipeline vl_features vl_model nlohmann_json::nlohmann_json opencv_core
       opencv_imgproc
  LABELS slow)
# Exercises the real-time threads (reader, bounded queue, matching worker) on a
# short synthetic input; run it in a -DVL_SANITIZE=thread build.
vl_test(pipeline_realtime_test
  SOURCES realtime_test.cc
  LIBS vl_pipeline vl_features vl_model nlohmann_json::nlohmann_json opencv_core
       opencv_imgproc)
vl_test(pipeline_query_test
  SOURCES query_test.cc
  LIBS vl_pipeline vl_dataset vl_geometry opencv_core opencv_imgcodecs)
