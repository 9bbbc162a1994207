#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "localizer/base/image.h"

namespace vl::synth {

// H.264 (libx264, yuv420p) in MP4 with an optional AAC mono track, at
// phone-like quality. Deterministic: the encoder runs on one thread.
struct VideoWriterOptions {
  int width = 1280;                 // Pixels (even).
  int height = 720;                 // Pixels (even).
  double fps = 30.0;                // Frames per second.
  int crf = 23;                     // x264 constant rate factor (lower=better).
  int max_bitrate_kbps = 12000;     // VBV cap, kbit/s, like a phone's encoder.
  std::string preset = "veryfast";  // x264 speed preset.
  int gop_frames = 30;              // Key frame interval, frames.
  int audio_sample_rate = 0;        // Hz; 0 = no audio track.
  int audio_bitrate_kbps = 96;      // AAC bit rate, kbit/s.
  // Ticks per second of the frames' presentation timestamps, which
  // WriteFrame(bgr, t_s) gives (variable frame rate); 0: constant rate,
  // frame i at i / fps.
  int timescale = 0;
  // Clockwise turn that shows the stored frames upright, written as the
  // stream's display matrix (a phone's portrait video): 0, 90, 180 or 270.
  int rotation_deg = 0;
  // The container's creation_time, Unix seconds (UTC) as the recording
  // device's clock gave it; MP4 keeps whole seconds. Unset: none written.
  std::optional<int64_t> creation_time_unix_s;
  void Check() const;  // Throws ConfigError.
};

// Writes one video file atomically: frames go to a temporary file, renamed
// over `path` by Finish(); destroyed without Finish() leaves `path` alone.
class VideoWriter {
 public:
  VideoWriter(const std::filesystem::path& path,
              const VideoWriterOptions& options);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // The whole soundtrack (mono, [-1, 1]), before the first frame; it is
  // interleaved with the frames as they come. Needs audio_sample_rate > 0.
  void SetAudio(std::vector<float> samples);
  // A BGR frame of the configured size. Throws FileError on encoder errors.
  void WriteFrame(const Image& bgr);
  // The same at `t_s` seconds from the first frame (rounded to the
  // timescale), for a writer with timescale > 0; times must increase.
  void WriteFrame(const Image& bgr, double t_s);
  // Flushes the encoders, writes the trailer and renames into place.
  void Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vl::synth
