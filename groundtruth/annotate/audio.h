#pragma once

#include <filesystem>
#include <vector>

namespace vl::annotate {

// A decoded audio track, mixed down to mono.
struct AudioTrack {
  int sample_rate = 0;         // Samples per second.
  std::vector<float> samples;  // Mono, nominally in [-1, 1].
  // Time of samples[0] in seconds from the video's start (the first video
  // frame), so that sample i is at start_s + i / sample_rate.
  double start_s = 0.0;
};

// Decodes the first audio stream of a media file with the FFmpeg libraries.
// Throws FileError naming the file if it cannot be opened or has no audio.
AudioTrack DecodeAudio(const std::filesystem::path& path);

// What the annotation tools need to know about a video's frames.
struct VideoInfo {
  double fps = 0.0;  // Frames per second of the first video stream.
  long frames = 0;   // Number of frames (counted from the stream or estimated).
  bool has_audio = false;
  int width = 0;   // Pixels.
  int height = 0;  // Pixels.
};

// Throws FileError naming the file if it cannot be opened or has no video.
VideoInfo ProbeVideo(const std::filesystem::path& path);

// Frame times per SPEC.md: frame_index / fps for every frame.
std::vector<double> FrameTimes(const VideoInfo& info);

}  // namespace vl::annotate
