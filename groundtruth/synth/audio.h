#pragma once

#include <cstdint>
#include <vector>

namespace vl::synth {

// The query videos' soundtrack: the walker presses a clicker as they pass
// each landmark (with human timing jitter and the odd double press), over
// background noise and footsteps.
struct AudioOptions {
  int sample_rate = 48000;                 // Samples per second, Hz.
  double click_jitter_s = 0.1;             // Std dev of press timing, seconds.
  double double_press_probability = 0.15;  // Chance a press is doubled.
  double double_press_gap_s = 0.18;        // Mean gap of a double press, s.
  double click_level = 0.5;                // Click peak, full scale = 1.
  double noise_level = 0.01;               // Background noise RMS, full scale.
  double footstep_level = 0.08;            // Footstep peak; 0 for none.
  double step_hz = 1.8;                    // Footstep rate, Hz.
  uint64_t seed = 1;                       // Jitter, presses and noise.
  void Check() const;                      // Throws ConfigError.
};

struct Click {
  int index = 0;        // Landmark the press was meant for (route order).
  double t = 0.0;       // Exact time of the click, seconds from the start.
  bool repeat = false;  // The second press of a double press.
};

struct Soundtrack {
  int sample_rate = 0;         // Hz.
  std::vector<float> samples;  // Mono, in [-1, 1].
  std::vector<Click> clicks;   // In time order.
};

// `pass_times[i]`: when the walker passes landmark i (seconds). Presses
// falling outside [0, duration_s] are dropped.
Soundtrack SynthesizeSoundtrack(double duration_s,
                                const std::vector<double>& pass_times,
                                const AudioOptions& options);

}  // namespace vl::synth
