#pragma once

#include <filesystem>
#include <vector>

namespace vl::annotate {

// A decoded audio track, mixed down to mono.
struct AudioTrack {
  int sample_rate = 0;         // Samples per second.
  std::vector<float> samples;  // Mono, nominally in [-1, 1].
  // Time of samples[0] in seconds from the video's start (the first video
  // frame's presentation time, as ProbeVideoFile's frame times count), so
  // that sample i is at start_s + i / sample_rate.
  double start_s = 0.0;
};

// Decodes the first audio stream of a media file with the FFmpeg libraries.
// Throws FileError naming the file if it cannot be opened or has no audio.
AudioTrack DecodeAudio(const std::filesystem::path& path);

}  // namespace vl::annotate
