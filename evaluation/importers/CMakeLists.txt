vl_library(vl_importers SOURCES importers.cc PUBLIC_LIBS vl_base PRIVATE_LIBS
               vl_geometry vl_dataset spdlog::spdlog Eigen3::Eigen opencv_core
                   opencv_imgproc opencv_imgcodecs)
