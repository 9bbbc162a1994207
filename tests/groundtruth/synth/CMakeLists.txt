vl_test(synth_render_test
  SOURCES world_renderer_test.cc
  LIBS vl_synth vl_geometry)
vl_benchmark(synth_render_benchmark
  SOURCES synth_render_benchmark.cc
  LIBS vl_synth vl_geometry opencv_core opencv_features2d opencv_imgcodecs opencv_imgproc)
# Recording a world into a dataset (dataset).
vl_test(synth_dataset_unit_test
  SOURCES trajectory_test.cc gps_test.cc audio_test.cc jpeg_exif_test.cc video_writer_test.cc
  LIBS vl_synth vl_geometry vl_base PkgConfig::FFMPEG opencv_core opencv_imgcodecs opencv_videoio)
vl_test(synth_dataset_test
  SOURCES dataset_test.cc
  LIBS vl_synth vl_dataset vl_geo vl_geometry vl_base
  LABELS slow)
# The phone preset: frame times, rotation, lens, GPS log, calibration video.
vl_test(synth_phone_test
  SOURCES phone_test.cc
  LIBS vl_synth vl_mapping vl_calibration vl_dataset vl_geo vl_geometry vl_base)
