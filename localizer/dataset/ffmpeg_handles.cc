#include "localizer/dataset/ffmpeg_handles.h"

extern "C" {
#include <libavutil/error.h>
}

namespace vl::ffmpeg {

std::string ErrorText(int code) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buffer, sizeof(buffer));
  return buffer;
}

}  // namespace vl::ffmpeg
