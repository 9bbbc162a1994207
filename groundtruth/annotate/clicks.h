#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "groundtruth/annotate/audio.h"

namespace vl::annotate {

// Finds the clicker presses in a walk's audio: short broadband transients. The
// signal is high-passed (footsteps and traffic rumble are mostly low
// frequency), its envelope compared with an adaptive threshold (running median
// plus a multiple of the running MAD), and each event's onset refined to the
// sample on the filtered waveform.
struct ClickDetectorOptions {
  double highpass_hz = 1500.0;   // High-pass corner (Hz), 4th order.
  double envelope_ms = 2.0;      // RMS envelope window (ms).
  double hop_ms = 1.0;           // Envelope step (ms).
  double background_s = 1.0;     // Running median/MAD window (s).
  double threshold_mads = 10.0;  // Envelope above median, in MADs (x1.4826).
  double min_ratio = 5.0;        // And at least this times the median (linear).
  double min_separation_s =
      0.05;              // Envelope peaks closer than this are one event (s).
  double merge_s = 0.3;  // Presses closer than this are one click (s).
  double max_event_s = 0.08;  // Events longer than this are not clicks (s).
  double silence_rms =
      1e-5;            // Whole-track RMS below this is silence (full scale).
  void Check() const;  // Throws ConfigError.
};

struct Click {
  double t = 0.0;  // Seconds from the video start (onset of the press).
  double confidence = 1.0;  // In [0, 1]: how far the peak clears the threshold.
  int presses = 1;          // Presses merged into this click (double presses).
};

enum class ClickStatus { kOk, kSilent, kNoClicks };

struct ClickDetection {
  ClickStatus status = ClickStatus::kOk;
  std::vector<Click> clicks;
  int merged_presses =
      0;  // Presses folded into an earlier click within merge_s.
  double noise_rms = 0.0;  // Median high-passed envelope (full scale).
};

ClickDetection DetectClicks(const AudioTrack& audio,
                            const ClickDetectorOptions& options);

// Folds presses closer than merge_s to the previous kept one into it.
std::vector<Click> MergeDoublePresses(const std::vector<Click>& clicks,
                                      double merge_s, int* merged = nullptr);

// CLICKS.csv (docs/outputs.md): header `index,t,confidence`. ClicksCsv is its
// text; WriteClicksCsv writes it atomically.
std::string ClicksCsv(const std::vector<Click>& clicks);
void WriteClicksCsv(const std::filesystem::path& path,
                    const std::vector<Click>& clicks);
std::vector<Click> ReadClicksCsv(const std::filesystem::path& path);

// A hand-made list of click times: a CLICKS.csv, or one time (seconds) per
// line with optional '#' comments. Throws FileError naming the file and line;
// times must be finite, non-negative and increasing.
std::vector<Click> ReadClickTimes(const std::filesystem::path& path);

}  // namespace vl::annotate
