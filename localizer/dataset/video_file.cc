#include "localizer/dataset/video_file.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/display.h>
#include <libavutil/log.h>
#include <libavutil/parseutils.h>
#include <libswscale/swscale.h>
}

#include <spdlog/spdlog.h>
#include <opencv2/core.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"
#include "localizer/dataset/ffmpeg_handles.h"

namespace vl {
namespace fs = std::filesystem;
namespace {

using ffmpeg::FormatPtr;
using ffmpeg::PacketPtr;

std::string AvError(int code) { return ffmpeg::ErrorText(code); }

// The demuxer and decoder report damaged streams through their own log; vl
// reports them as errors naming the file instead.
void QuietFfmpeg() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_FATAL); });
}

// Opens the file and finds its best video stream (index in *stream).
FormatPtr OpenVideo(const fs::path& path, int* stream) {
  QuietFfmpeg();
  AVFormatContext* raw = nullptr;
  int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (rc < 0) {
    throw FileError(path.string(),
                    "cannot be opened as a video (" + AvError(rc) + ")");
  }
  FormatPtr format(raw);
  rc = avformat_find_stream_info(format.get(), nullptr);
  if (rc < 0) {
    throw FileError(path.string(), "cannot be read as a video (" + AvError(rc) +
                                       "; corrupt file?)");
  }
  *stream =
      av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (*stream < 0) throw FileError(path.string(), "has no video stream");
  for (unsigned i = 0; i < format->nb_streams; ++i) {
    if (static_cast<int>(i) != *stream)
      format->streams[i]->discard = AVDISCARD_ALL;
  }
  return format;
}

// The display matrix as a clockwise turn of 0, 90, 180 or 270 degrees.
int RotationOf(const AVStream* stream, const fs::path& path) {
  size_t size = 0;
  const uint8_t* matrix =
      av_stream_get_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, &size);
  if (matrix == nullptr || size < 9 * sizeof(int32_t)) return 0;
  // av_display_rotation_get is counter-clockwise.
  const double angle =
      -av_display_rotation_get(reinterpret_cast<const int32_t*>(matrix));
  if (!std::isfinite(angle)) return 0;
  const double quarter = std::round(angle / 90.0);
  if (std::abs(angle - 90.0 * quarter) > 1.0) {
    throw FileError(path.string(), "rotation tag of " + std::to_string(angle) +
                                       " degrees is not a multiple of 90");
  }
  return static_cast<int>(((static_cast<long>(quarter) % 4) + 4) % 4) * 90;
}

std::optional<double> CreationTime(const AVFormatContext* format) {
  const AVDictionaryEntry* entry =
      av_dict_get(format->metadata, "creation_time", nullptr, 0);
  int64_t us = 0;
  if (entry == nullptr || av_parse_time(&us, entry->value, 0) < 0)
    return std::nullopt;
  return static_cast<double>(us) * 1e-6;
}

struct PacketTimes {
  std::vector<int64_t> pts, dts;  // Decode order; AV_NOPTS_VALUE if unset.
};

PacketTimes ReadPacketTimes(AVFormatContext* format, int stream,
                            const fs::path& path) {
  PacketTimes times;
  PacketPtr packet(av_packet_alloc());
  for (;;) {
    const int rc = av_read_frame(format, packet.get());
    if (rc == AVERROR_EOF) break;
    if (rc < 0) {
      throw FileError(path.string(), "cannot read packet " +
                                         std::to_string(times.pts.size()) +
                                         " (" + AvError(rc) + ")");
    }
    // Packets an edit list cuts are decoded but never shown.
    if (packet->stream_index == stream &&
        (packet->flags & AV_PKT_FLAG_DISCARD) == 0) {
      times.pts.push_back(packet->pts);
      times.dts.push_back(packet->dts);
    }
    av_packet_unref(packet.get());
  }
  return times;
}

std::string Seconds(int64_t ts, AVRational base) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6f s", ts * av_q2d(base));
  return text;
}

// Throws if `ts` (in the order given) ever fails to increase.
void CheckIncreasing(const std::vector<int64_t>& ts, AVRational base,
                     const std::string& order, const fs::path& path) {
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (ts[i] == AV_NOPTS_VALUE || ts[i - 1] == AV_NOPTS_VALUE) continue;
    if (ts[i] > ts[i - 1]) continue;
    throw FileError(path.string(),
                    "frame timestamps " +
                        std::string(ts[i] == ts[i - 1] ? "repeat" : "go back") +
                        " at frame " + std::to_string(i) + " in " + order +
                        " order (" + Seconds(ts[i], base) + " after " +
                        Seconds(ts[i - 1], base) + ")");
  }
}

// Presentation timestamps in presentation order, checked: the decode clock
// must advance, no two frames may share a time, and a stream without frame
// reordering must present in decode order.
std::vector<int64_t> PresentationTimes(const PacketTimes& packets,
                                       const AVStream* stream,
                                       const fs::path& path) {
  const AVRational base = stream->time_base;
  CheckIncreasing(packets.dts, base, "decode", path);
  std::vector<int64_t> pts = packets.pts;
  const std::size_t missing =
      std::count(pts.begin(), pts.end(), AV_NOPTS_VALUE);
  if (missing == pts.size() &&
      std::count(packets.dts.begin(), packets.dts.end(), AV_NOPTS_VALUE) == 0 &&
      stream->codecpar->video_delay == 0) {
    pts = packets.dts;  // A stream without reordering presents as it decodes.
  } else if (missing == pts.size()) {
    return {};
  } else if (missing > 0) {
    const auto at = std::find(pts.begin(), pts.end(), AV_NOPTS_VALUE);
    throw FileError(path.string(), "frame " + std::to_string(at - pts.begin()) +
                                       " has no timestamp");
  }
  if (stream->codecpar->video_delay == 0)
    CheckIncreasing(pts, base, "decode", path);
  std::sort(pts.begin(), pts.end());
  CheckIncreasing(pts, base, "presentation", path);
  return pts;
}

double NominalFps(const AVStream* stream) {
  AVRational rate = stream->avg_frame_rate;
  if (rate.num <= 0 || rate.den <= 0) rate = stream->r_frame_rate;
  if (rate.num <= 0 || rate.den <= 0) return 0.0;
  return av_q2d(rate);
}

}  // namespace

std::array<int32_t, 9> DisplayMatrixForTurn(int degrees) {
  // FFmpeg's tools read -av_display_rotation_get() as the clockwise turn;
  // av_display_rotation_set() is not its inverse in every FFmpeg version,
  // so the matrix is written out.
  const double radians = degrees * M_PI / 180.0;
  const auto fixed = [](double v) {
    return static_cast<int32_t>(std::lround(v * (1 << 16)));
  };
  std::array<int32_t, 9> m{};
  m[0] = fixed(std::cos(radians));
  m[1] = fixed(std::sin(radians));
  m[3] = fixed(-std::sin(radians));
  m[4] = fixed(std::cos(radians));
  m[8] = 1 << 30;
  return m;
}

VideoFileInfo ProbeVideoFile(const fs::path& path, double fallback_fps) {
  int index = -1;
  FormatPtr format = OpenVideo(path, &index);
  const AVStream* stream = format->streams[index];
  VideoFileInfo info;
  info.has_audio = av_find_best_stream(format.get(), AVMEDIA_TYPE_AUDIO, -1, -1,
                                       nullptr, 0) >= 0;
  info.stored_width = stream->codecpar->width;
  info.stored_height = stream->codecpar->height;
  info.rotation_deg = RotationOf(stream, path);
  const bool turned = info.rotation_deg % 180 != 0;
  info.width = turned ? info.stored_height : info.stored_width;
  info.height = turned ? info.stored_width : info.stored_height;
  info.nominal_fps = NominalFps(stream);
  info.creation_time_s = CreationTime(format.get());

  const PacketTimes packets = ReadPacketTimes(format.get(), index, path);
  if (packets.pts.empty()) throw FileError(path.string(), "holds no frames");
  const std::vector<int64_t> pts = PresentationTimes(packets, stream, path);
  info.has_timestamps = !pts.empty();
  if (info.has_timestamps) {
    const AVRational base = stream->time_base;
    info.first_pts_s = pts.front() * av_q2d(base);
    for (int64_t p : pts) {
      info.frame_times.push_back(static_cast<double>(p - pts.front()) *
                                 base.num / base.den);
    }
  } else {
    const double fps = fallback_fps > 0 ? fallback_fps : info.nominal_fps;
    if (!(fps > 0)) {
      throw FileError(path.string(),
                      "has neither frame timestamps nor a frame rate; give one "
                      "(fps)");
    }
    for (std::size_t i = 0; i < packets.pts.size(); ++i)
      info.frame_times.push_back(i / fps);
  }
  return info;
}

struct VideoFileDecoder::Impl {
  fs::path path;
  int rotation_deg = 0;
  FormatPtr format;
  int stream = -1;
  AVRational time_base{1, 1};
  ffmpeg::CodecPtr codec;
  PacketPtr packet;
  ffmpeg::FramePtr frame;
  ffmpeg::SwsPtr sws;
  bool flushed = false;

  // The next decoded frame into `frame`; false at the end.
  bool Receive() {
    for (;;) {
      int rc = avcodec_receive_frame(codec.get(), frame.get());
      if (rc == 0) return true;
      if (rc == AVERROR_EOF) return false;
      if (rc != AVERROR(EAGAIN)) Fail("cannot decode a frame", rc);
      if (flushed) return false;
      rc = av_read_frame(format.get(), packet.get());
      if (rc == AVERROR_EOF) {
        avcodec_send_packet(codec.get(), nullptr);
        flushed = true;
        continue;
      }
      if (rc < 0) Fail("cannot read a packet", rc);
      if (packet->stream_index == stream) {
        rc = avcodec_send_packet(codec.get(), packet.get());
        // A damaged packet loses its frame; the frame count tells.
        if (rc < 0 && rc != AVERROR_INVALIDDATA) Fail("cannot decode", rc);
      }
      av_packet_unref(packet.get());
    }
  }

  void Convert(Image* out) {
    const AVFrame& f = *frame;
    sws.reset(sws_getCachedContext(sws.release(), f.width, f.height,
                                   static_cast<AVPixelFormat>(f.format),
                                   f.width, f.height, AV_PIX_FMT_BGR24,
                                   SWS_BICUBIC, nullptr, nullptr, nullptr));
    if (!sws) throw FileError(path.string(), "cannot convert its pixel format");
    Image bgr(f.width, f.height, 3);
    uint8_t* dst[1] = {bgr.data()};
    const int dst_stride[1] = {bgr.stride()};
    sws_scale(sws.get(), f.data, f.linesize, 0, f.height, dst, dst_stride);
    if (rotation_deg == 0) {
      *out = std::move(bgr);
      return;
    }
    const int code = rotation_deg == 90    ? cv::ROTATE_90_CLOCKWISE
                     : rotation_deg == 180 ? cv::ROTATE_180
                                           : cv::ROTATE_90_COUNTERCLOCKWISE;
    cv::Mat upright;
    cv::rotate(AsMat(bgr), upright, code);
    *out = ToImage(upright);
  }

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw FileError(path.string(), what + " (" + AvError(code) + ")");
  }
};

VideoFileDecoder::VideoFileDecoder(const fs::path& path, int rotation_deg)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.rotation_deg = rotation_deg;
  m.format = OpenVideo(path, &m.stream);
  const AVStream* stream = m.format->streams[m.stream];
  m.time_base = stream->time_base;
  const AVCodec* decoder = avcodec_find_decoder(stream->codecpar->codec_id);
  if (decoder == nullptr)
    throw FileError(path.string(), "no decoder for its video codec");
  m.codec.reset(avcodec_alloc_context3(decoder));
  int rc = avcodec_parameters_to_context(m.codec.get(), stream->codecpar);
  m.codec->thread_count = 0;  // FFmpeg picks one per core, as OpenCV does.
  if (rc >= 0) rc = avcodec_open2(m.codec.get(), decoder, nullptr);
  if (rc < 0) m.Fail("cannot open the video decoder", rc);
  m.packet.reset(av_packet_alloc());
  m.frame.reset(av_frame_alloc());
}

VideoFileDecoder::~VideoFileDecoder() = default;

bool VideoFileDecoder::Next(std::optional<double>* pts_s, Image* image) {
  Impl& m = *impl_;
  if (!m.Receive()) return false;
  int64_t pts = m.frame->pts;
  if (pts == AV_NOPTS_VALUE) pts = m.frame->best_effort_timestamp;
  *pts_s = pts == AV_NOPTS_VALUE
               ? std::nullopt
               : std::optional<double>(pts * av_q2d(m.time_base));
  if (image != nullptr) m.Convert(image);
  av_frame_unref(m.frame.get());
  return true;
}

}  // namespace vl
