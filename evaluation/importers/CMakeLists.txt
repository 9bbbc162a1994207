vl_library(vl_importers SOURCES importers.cc video_import.cc PUBLIC_LIBS vl_base
           PRIVATE_LIBS vl_geometry vl_dataset vl_geo vl_calibration vl_annotate spdlog::spdlog
               Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
           PRIVATE_HEADERS import_files.h)
