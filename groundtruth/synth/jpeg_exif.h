#pragma once

#include <optional>
#include <string>

#include "localizer/base/image.h"

namespace vl::synth {

// What a phone writes into a still photo's EXIF block.
struct PhotoExif {
  std::string date_time_original;    // "YYYY:MM:DD HH:MM:SS" (local time).
  std::string subsec_time_original;  // Fraction of the second, e.g. "250".
  std::string make = "vl";           // Camera maker.
  std::string model = "vl-synth";    // Camera model.
};

// JPEG bytes of a BGR (or grey) image with an EXIF APP1 segment right after
// the start-of-image marker. `quality` in [1, 100].
std::string EncodeJpegWithExif(const Image& image, int quality,
                               const PhotoExif& exif);

// DateTimeOriginal of JPEG bytes, nullopt if there is no EXIF or no tag.
std::optional<std::string> ReadExifDateTimeOriginal(const std::string& jpeg);

// "YYYY:MM:DD HH:MM:SS" of a Unix time (UTC), and its milliseconds as text.
std::string ExifDateTime(double unix_time_s);
std::string ExifSubsec(double unix_time_s);

}  // namespace vl::synth
