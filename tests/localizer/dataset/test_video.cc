#include "tests/localizer/dataset/test_video.h"

#include "localizer/dataset/video_file.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace vl::testing_util {
namespace {

void Check(int rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("test video: " + what);
}

}  // namespace

// Encodes with ascending encoder times, then stamps each packet (one per
// frame, in order, as there is no reordering) with the times asked for.
void WriteTestVideo(const std::filesystem::path& path, const TestVideo& video) {
  const int width = video.frames.at(0).cols, height = video.frames.at(0).rows;
  AVFormatContext* format = nullptr;
  Check(avformat_alloc_output_context2(&format, nullptr, "mp4", path.c_str()),
        "muxer");
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  AVStream* stream = avformat_new_stream(format, nullptr);
  AVCodecContext* enc = avcodec_alloc_context3(h264);
  enc->width = width;
  enc->height = height;
  enc->pix_fmt = AV_PIX_FMT_YUV420P;
  enc->time_base = AVRational{1, video.time_base_hz};
  enc->framerate = AVRational{30, 1};
  enc->max_b_frames = 0;
  enc->gop_size = 10;
  enc->thread_count = 1;
  if (format->oformat->flags & AVFMT_GLOBALHEADER)
    enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(enc->priv_data, "preset", "ultrafast", 0);
  av_opt_set(enc->priv_data, "crf", "10", 0);
  Check(avcodec_open2(enc, h264, nullptr), "encoder");
  avcodec_parameters_from_context(stream->codecpar, enc);
  stream->time_base = enc->time_base;
  if (video.rotation_deg != 0) {
    const std::array<int32_t, 9> turn =
        DisplayMatrixForTurn(video.rotation_deg);
    uint8_t* matrix = av_stream_new_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX,
                                              sizeof(turn));
    std::memcpy(matrix, turn.data(), sizeof(turn));
  }
  Check(avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE), "open");
  Check(avformat_write_header(format, nullptr), "header");

  AVFrame* yuv = av_frame_alloc();
  yuv->format = AV_PIX_FMT_YUV420P;
  yuv->width = width;
  yuv->height = height;
  Check(av_frame_get_buffer(yuv, 0), "frame");
  SwsContext* sws = sws_getContext(width, height, AV_PIX_FMT_BGR24, width,
                                   height, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                                   nullptr, nullptr, nullptr);
  AVPacket* packet = av_packet_alloc();
  std::size_t written = 0;
  auto drain = [&] {
    while (avcodec_receive_packet(enc, packet) == 0) {
      packet->pts = video.pts.at(written);
      packet->dts = video.dts.empty() ? packet->pts : video.dts.at(written);
      // The frame lasts until the next one (the last as long as the one
      // before), so that the muxer's edit list shows every frame.
      const std::size_t k = written, n = video.pts.size();
      const std::size_t a = k + 1 < n ? k : k - 1, b = a + 1;
      packet->duration =
          n > 1 ? std::max<int64_t>(1, video.pts[b] - video.pts[a]) : 1;
      av_packet_rescale_ts(packet, AVRational{1, video.time_base_hz},
                           stream->time_base);
      packet->stream_index = stream->index;
      ++written;
      Check(av_write_frame(format, packet), "packet");
    }
  };
  for (std::size_t i = 0; i < video.frames.size(); ++i) {
    Check(av_frame_make_writable(yuv), "writable");
    const uint8_t* src[1] = {video.frames[i].data};
    const int stride[1] = {static_cast<int>(video.frames[i].step)};
    sws_scale(sws, src, stride, 0, height, yuv->data, yuv->linesize);
    yuv->pts = static_cast<int64_t>(i);
    Check(avcodec_send_frame(enc, yuv), "encode");
    drain();
  }
  avcodec_send_frame(enc, nullptr);
  drain();
  Check(av_write_trailer(format), "trailer");
  avio_closep(&format->pb);
  av_packet_free(&packet);
  sws_freeContext(sws);
  av_frame_free(&yuv);
  avcodec_free_context(&enc);
  avformat_free_context(format);
}

}  // namespace vl::testing_util
