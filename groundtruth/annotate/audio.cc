#include "groundtruth/annotate/audio.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

#include <spdlog/spdlog.h>

#include "localizer/base/error.h"
#include "localizer/dataset/ffmpeg_handles.h"
#include "localizer/dataset/video_file.h"

namespace vl::annotate {
namespace {

using ffmpeg::FormatPtr;

std::string AvError(int code) { return ffmpeg::ErrorText(code); }

FormatPtr OpenInput(const std::filesystem::path& path) {
  AVFormatContext* raw = nullptr;
  int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (rc < 0)
    throw FileError(path.string(), "cannot open media: " + AvError(rc));
  FormatPtr format(raw);
  rc = avformat_find_stream_info(format.get(), nullptr);
  if (rc < 0)
    throw FileError(path.string(), "cannot read stream info: " + AvError(rc));
  return format;
}

double StreamStart(const AVStream* stream) {
  if (stream == nullptr || stream->start_time == AV_NOPTS_VALUE) return 0.0;
  return stream->start_time * av_q2d(stream->time_base);
}

// The audio stream's decoder, opened. Throws FileError.
ffmpeg::CodecPtr OpenAudioDecoder(const std::filesystem::path& path,
                                  const AVStream* stream) {
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  if (codec == nullptr)
    throw FileError(path.string(), "no decoder for its audio codec");
  ffmpeg::CodecPtr decoder(avcodec_alloc_context3(codec));
  if (!decoder)
    throw FileError(path.string(), "out of memory for the audio decoder");
  int rc = avcodec_parameters_to_context(decoder.get(), stream->codecpar);
  if (rc >= 0) rc = avcodec_open2(decoder.get(), codec, nullptr);
  if (rc < 0)
    throw FileError(path.string(), "cannot open audio decoder: " + AvError(rc));
  if (decoder->ch_layout.nb_channels <= 0) {
    av_channel_layout_default(&decoder->ch_layout, 1);
  }
  if (decoder->sample_rate <= 0)
    throw FileError(path.string(), "audio has no sample rate");
  return decoder;
}

// A mix-down to mono float at the decoder's own rate, so that onsets keep
// sample accuracy. Throws FileError.
ffmpeg::SwrPtr MonoResampler(const std::filesystem::path& path,
                             AVCodecContext* decoder) {
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  SwrContext* swr_raw = nullptr;
  int rc = swr_alloc_set_opts2(&swr_raw, &mono, AV_SAMPLE_FMT_FLT,
                               decoder->sample_rate, &decoder->ch_layout,
                               decoder->sample_fmt, decoder->sample_rate, 0,
                               nullptr);
  ffmpeg::SwrPtr swr(swr_raw);
  if (rc >= 0) rc = swr_init(swr.get());
  if (rc < 0)
    throw FileError(path.string(), "cannot set up resampling: " + AvError(rc));
  return swr;
}

// Decodes one audio stream's packets into a mono track whose start is on
// the video's clock.
class MonoTrackDecoder {
 public:
  MonoTrackDecoder(const std::filesystem::path& path, const AVStream* stream,
                   double video_start_s)
      : path_(path),
        stream_(stream),
        video_start_s_(video_start_s),
        decoder_(OpenAudioDecoder(path, stream)),
        swr_(MonoResampler(path, decoder_.get())),
        frame_(av_frame_alloc()) {
    track_.sample_rate = decoder_->sample_rate;
  }

  // A null packet flushes the decoder.
  void Decode(const AVPacket* packet) {
    const int sent = avcodec_send_packet(decoder_.get(), packet);
    if (packet != nullptr && sent < 0 && sent != AVERROR(EAGAIN)) {
      spdlog::warn("{}: skipping a corrupt audio packet ({})", path_.string(),
                   AvError(sent));
    }
    Drain();
  }

  AudioTrack& track() { return track_; }

 private:
  void Drain() {
    while (true) {
      const int r = avcodec_receive_frame(decoder_.get(), frame_.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0)
        throw FileError(path_.string(), "audio decoding failed: " + AvError(r));
      if (!have_start_) {
        const int64_t pts = frame_->best_effort_timestamp;
        const double first = pts == AV_NOPTS_VALUE
                                 ? StreamStart(stream_)
                                 : pts * av_q2d(stream_->time_base);
        track_.start_s = first - video_start_s_;
        have_start_ = true;
      }
      AppendFrame();
      av_frame_unref(frame_.get());
    }
  }

  void AppendFrame() {
    const int capacity = swr_get_out_samples(swr_.get(), frame_->nb_samples);
    const std::size_t old_size = track_.samples.size();
    track_.samples.resize(old_size +
                          static_cast<std::size_t>(std::max(capacity, 0)));
    uint8_t* out = reinterpret_cast<uint8_t*>(track_.samples.data() + old_size);
    const int got = swr_convert(
        swr_.get(), &out, capacity,
        const_cast<const uint8_t**>(frame_->extended_data), frame_->nb_samples);
    if (got < 0)
      throw FileError(path_.string(),
                      "audio resampling failed: " + AvError(got));
    track_.samples.resize(old_size + static_cast<std::size_t>(got));
  }

  const std::filesystem::path path_;
  const AVStream* stream_;
  const double video_start_s_;
  ffmpeg::CodecPtr decoder_;
  ffmpeg::SwrPtr swr_;
  ffmpeg::FramePtr frame_;
  bool have_start_ = false;
  AudioTrack track_;
};

}  // namespace

AudioTrack DecodeAudio(const std::filesystem::path& path) {
  FormatPtr format = OpenInput(path);
  const int audio_index =
      av_find_best_stream(format.get(), AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (audio_index < 0) throw FileError(path.string(), "has no audio track");
  const int video_index =
      av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const AVStream* stream = format->streams[audio_index];
  const double video_start =
      video_index >= 0 ? ProbeVideoFile(path).first_pts_s : StreamStart(stream);
  MonoTrackDecoder decoder(path, stream, video_start);
  ffmpeg::PacketPtr packet(av_packet_alloc());
  while (av_read_frame(format.get(), packet.get()) >= 0) {
    if (packet->stream_index == audio_index) decoder.Decode(packet.get());
    av_packet_unref(packet.get());
  }
  decoder.Decode(nullptr);
  AudioTrack& track = decoder.track();
  if (track.samples.empty())
    throw FileError(path.string(), "audio track has no samples");
  spdlog::info("{}: {} audio samples at {} Hz ({:.2f} s), starting at {:.4f} s",
               path.string(), track.samples.size(), track.sample_rate,
               track.samples.size() / static_cast<double>(track.sample_rate),
               track.start_s);
  return std::move(track);
}

}  // namespace vl::annotate
