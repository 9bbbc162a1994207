vl_library(vl_base
  SOURCES image.cc thread_pool.cc file_util.cc file_lock.cc stats.cc progress.cc tool_main.cc
          cpu_affinity.cc host_info.cc process.cc csv.cc
  PUBLIC_LIBS Threads::Threads CLI11::CLI11
  PRIVATE_LIBS spdlog::spdlog
  # Views between vl::Image and cv::Mat for .cc files that link OpenCV.
  PRIVATE_HEADERS opencv_interop.h)
