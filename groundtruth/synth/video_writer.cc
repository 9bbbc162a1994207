#include "groundtruth/synth/video_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <utility>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/dataset/video_file.h"
#include "localizer/geo/geodesy.h"

namespace vl::synth {
namespace {

std::string AvError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

}  // namespace

void VideoWriterOptions::Check() const {
  CheckOption(width > 0 && height > 0 && width % 2 == 0 && height % 2 == 0,
              "video: width and height must be positive and even");
  CheckOption(fps > 0.0 && fps <= 240.0, "video: fps must be in (0, 240]");
  CheckOption(crf >= 0 && crf <= 51, "video: crf must be in [0, 51]");
  CheckOption(max_bitrate_kbps > 0, "video: max_bitrate_kbps must be > 0");
  CheckOption(gop_frames > 0, "video: gop_frames must be > 0");
  CheckOption(audio_sample_rate >= 0, "video: audio_sample_rate must be >= 0");
  CheckOption(audio_bitrate_kbps > 0, "video: audio_bitrate_kbps must be > 0");
  CheckOption(timescale >= 0, "video: timescale must be >= 0");
  CheckOption(rotation_deg == 0 || rotation_deg == 90 || rotation_deg == 180 ||
                  rotation_deg == 270,
              "video: rotation_deg must be 0, 90, 180 or 270");
}

struct VideoWriter::Impl {
  std::filesystem::path path;
  VideoWriterOptions options;
  std::unique_ptr<AtomicFile> file;
  AVFormatContext* format = nullptr;
  AVCodecContext* video = nullptr;
  AVStream* video_stream = nullptr;
  AVFrame* yuv = nullptr;
  SwsContext* sws = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* audio_stream = nullptr;
  AVFrame* audio_frame = nullptr;
  AVPacket* packet = nullptr;
  std::vector<float> samples;
  std::size_t audio_pos = 0;
  int64_t frame_index = 0;
  int64_t last_pts = -1;
  bool finished = false;

  ~Impl() {
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
    avcodec_free_context(&video);
    avcodec_free_context(&audio);
    av_frame_free(&yuv);
    av_frame_free(&audio_frame);
    av_packet_free(&packet);
    sws_freeContext(sws);
  }

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw FileError(path.string(), what + ": " + AvError(code));
  }

  // Sends `frame` (nullptr to flush) and writes the packets that come out.
  void Encode(AVCodecContext* enc, AVStream* stream, AVFrame* frame) {
    int rc = avcodec_send_frame(enc, frame);
    if (rc < 0) Fail("encoding", rc);
    for (;;) {
      rc = avcodec_receive_packet(enc, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) Fail("encoding", rc);
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);
      if (rc < 0) Fail("writing", rc);
    }
  }

  // Encodes audio up to `until_s` seconds (all of it if negative).
  void EncodeAudioUntil(double until_s) {
    if (!audio) return;
    const int n = audio->frame_size;
    while (audio_pos < samples.size()) {
      const double t = static_cast<double>(audio_pos) / audio->sample_rate;
      if (until_s >= 0.0 && t >= until_s) break;
      int rc = av_frame_make_writable(audio_frame);
      if (rc < 0) Fail("audio frame", rc);
      float* dst = reinterpret_cast<float*>(audio_frame->data[0]);
      const std::size_t count =
          std::min<std::size_t>(n, samples.size() - audio_pos);
      std::copy_n(samples.begin() + audio_pos, count, dst);
      std::fill(dst + count, dst + n, 0.0f);
      audio_frame->pts = static_cast<int64_t>(audio_pos);
      audio_pos += count;
      Encode(audio, audio_stream, audio_frame);
    }
  }

  // The H.264 stream, its encoder, the YUV frame and the colour conversion.
  void OpenVideo() {
    const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
    if (!h264) throw FileError(path.string(), "FFmpeg has no libx264 encoder");
    video_stream = avformat_new_stream(format, nullptr);
    video = avcodec_alloc_context3(h264);
    const AVRational rate = av_d2q(options.fps, 100000);
    video->width = options.width;
    video->height = options.height;
    video->pix_fmt = AV_PIX_FMT_YUV420P;
    video->framerate = rate;
    video->time_base = options.timescale > 0 ? AVRational{1, options.timescale}
                                             : av_inv_q(rate);
    video->gop_size = options.gop_frames;
    video->max_b_frames = 0;  // Phones stream without B-frames.
    video->thread_count = 1;  // Deterministic output.
    video->rc_max_rate = static_cast<int64_t>(options.max_bitrate_kbps) * 1000;
    video->rc_buffer_size = static_cast<int>(video->rc_max_rate * 2);
    video->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) {
      video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    av_opt_set(video->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(video->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
    int rc = avcodec_open2(video, h264, nullptr);
    if (rc < 0) Fail("opening libx264", rc);
    avcodec_parameters_from_context(video_stream->codecpar, video);
    video_stream->time_base = video->time_base;
    video_stream->avg_frame_rate = rate;
    if (options.rotation_deg != 0) {
      const std::array<int32_t, 9> turn =
          DisplayMatrixForTurn(options.rotation_deg);
      uint8_t* matrix = av_stream_new_side_data(
          video_stream, AV_PKT_DATA_DISPLAYMATRIX, sizeof(turn));
      if (!matrix) throw FileError(path.string(), "cannot tag the rotation");
      std::memcpy(matrix, turn.data(), sizeof(turn));
    }

    yuv = av_frame_alloc();
    yuv->format = AV_PIX_FMT_YUV420P;
    yuv->width = options.width;
    yuv->height = options.height;
    rc = av_frame_get_buffer(yuv, 0);
    if (rc < 0) Fail("frame buffer", rc);
    sws = sws_getContext(options.width, options.height, AV_PIX_FMT_BGR24,
                         options.width, options.height, AV_PIX_FMT_YUV420P,
                         SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr,
                         nullptr, nullptr);
    if (!sws) throw FileError(path.string(), "cannot set up colour conversion");
  }

  // Encodes one BGR frame at `pts` (encoder time base), the audio first up
  // to `audio_until_s`.
  void WriteAt(const Image& bgr, int64_t pts, double audio_until_s) {
    CheckOption(!finished, "video: WriteFrame after Finish");
    CheckOption(bgr.width() == options.width &&
                    bgr.height() == options.height && bgr.channels() == 3,
                "video: frame size or channels differ from the options");
    EncodeAudioUntil(audio_until_s);
    int rc = av_frame_make_writable(yuv);
    if (rc < 0) Fail("frame buffer", rc);
    const uint8_t* src[1] = {bgr.data()};
    const int src_stride[1] = {bgr.stride()};
    sws_scale(sws, src, src_stride, 0, bgr.height(), yuv->data, yuv->linesize);
    yuv->pts = pts;
    last_pts = pts;
    ++frame_index;
    Encode(video, video_stream, yuv);
  }

  // The AAC mono stream, its encoder and frame.
  void OpenAudio() {
    const AVCodec* aac = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (!aac) throw FileError(path.string(), "FFmpeg has no AAC encoder");
    audio_stream = avformat_new_stream(format, nullptr);
    audio = avcodec_alloc_context3(aac);
    audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
    audio->sample_rate = options.audio_sample_rate;
    av_channel_layout_default(&audio->ch_layout, 1);
    audio->bit_rate = static_cast<int64_t>(options.audio_bitrate_kbps) * 1000;
    audio->time_base = AVRational{1, options.audio_sample_rate};
    audio->thread_count = 1;
    audio->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) {
      audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    }
    int rc = avcodec_open2(audio, aac, nullptr);
    if (rc < 0) Fail("opening the AAC encoder", rc);
    avcodec_parameters_from_context(audio_stream->codecpar, audio);
    audio_stream->time_base = audio->time_base;
    audio_frame = av_frame_alloc();
    audio_frame->format = audio->sample_fmt;
    audio_frame->sample_rate = audio->sample_rate;
    audio_frame->nb_samples = audio->frame_size;
    av_channel_layout_copy(&audio_frame->ch_layout, &audio->ch_layout);
    rc = av_frame_get_buffer(audio_frame, 0);
    if (rc < 0) Fail("audio buffer", rc);
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& path,
                         const VideoWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  // x264 and the AAC encoder chat at info level; vl's libraries stay quiet.
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_ERROR); });
  Impl& m = *impl_;
  m.path = path;
  m.options = options;
  m.file = std::make_unique<AtomicFile>(path);
  const std::string temp = m.file->temp_path().string();

  int rc =
      avformat_alloc_output_context2(&m.format, nullptr, "mp4", temp.c_str());
  if (rc < 0 || !m.format) m.Fail("mp4 muxer", rc);
  m.format->flags |= AVFMT_FLAG_BITEXACT;
  if (options.creation_time_unix_s) {
    const std::string stamp =
        FormatIsoTime(static_cast<double>(*options.creation_time_unix_s));
    av_dict_set(&m.format->metadata, "creation_time", stamp.c_str(), 0);
  }
  m.packet = av_packet_alloc();

  m.OpenVideo();
  if (options.audio_sample_rate > 0) m.OpenAudio();

  rc = avio_open(&m.format->pb, temp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) m.Fail("opening " + temp, rc);
  rc = avformat_write_header(m.format, nullptr);
  if (rc < 0) m.Fail("writing the header", rc);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::SetAudio(std::vector<float> samples) {
  CheckOption(impl_->audio != nullptr,
              "video: SetAudio needs audio_sample_rate > 0");
  CheckOption(impl_->frame_index == 0, "video: SetAudio after the first frame");
  impl_->samples = std::move(samples);
}

void VideoWriter::WriteFrame(const Image& bgr) {
  CheckOption(impl_->options.timescale == 0,
              "video: a writer with a timescale needs each frame's time");
  impl_->WriteAt(
      bgr, impl_->frame_index,
      static_cast<double>(impl_->frame_index + 1) / impl_->options.fps);
}

void VideoWriter::WriteFrame(const Image& bgr, double t_s) {
  Impl& m = *impl_;
  CheckOption(m.options.timescale > 0,
              "video: frame times need a writer with a timescale");
  const int64_t pts = std::llround(t_s * m.options.timescale);
  CheckOption(std::isfinite(t_s) && t_s >= 0.0 && pts > m.last_pts,
              "video: frame times must increase (from 0)");
  m.WriteAt(bgr, pts, t_s + 1.0 / m.options.fps);
}

void VideoWriter::Finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.Encode(m.video, m.video_stream, nullptr);
  if (m.audio) {
    m.EncodeAudioUntil(-1.0);
    m.Encode(m.audio, m.audio_stream, nullptr);
  }
  int rc = av_write_trailer(m.format);
  if (rc < 0) m.Fail("writing the trailer", rc);
  rc = avio_closep(&m.format->pb);
  if (rc < 0) m.Fail("closing", rc);
  m.file->Commit();
  m.finished = true;
}

}  // namespace vl::synth
