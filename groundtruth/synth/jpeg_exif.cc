#include "groundtruth/synth/jpeg_exif.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include <libexif/exif-data.h>
#include <opencv2/imgcodecs.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl::synth {
namespace {

void SetAscii(ExifData* data, ExifIfd ifd, ExifTag tag, const std::string& s) {
  ExifMem* mem = exif_mem_new_default();
  ExifEntry* entry = exif_entry_new_mem(mem);
  entry->tag = tag;
  entry->format = EXIF_FORMAT_ASCII;
  entry->components = s.size() + 1;
  entry->size = static_cast<unsigned int>(s.size() + 1);
  entry->data = static_cast<unsigned char*>(exif_mem_alloc(mem, entry->size));
  std::memcpy(entry->data, s.c_str(), s.size() + 1);
  exif_content_add_entry(data->ifd[ifd], entry);
  exif_entry_unref(entry);
  exif_mem_unref(mem);
}

}  // namespace

std::string EncodeJpegWithExif(const Image& image, int quality,
                               const PhotoExif& exif) {
  CheckOption(quality >= 1 && quality <= 100,
              "jpeg: quality must be in [1, 100]");
  CheckOption(!image.empty(), "jpeg: empty image");
  std::vector<uint8_t> jpeg;
  if (!cv::imencode(".jpg", AsMat(image), jpeg,
                    {cv::IMWRITE_JPEG_QUALITY, quality})) {
    throw ConfigError("jpeg: OpenCV could not encode the image");
  }
  // Built by hand rather than exif_data_fix(), which stamps the current time.
  ExifData* data = exif_data_new();
  exif_data_set_byte_order(data, EXIF_BYTE_ORDER_INTEL);
  SetAscii(data, EXIF_IFD_0, EXIF_TAG_MAKE, exif.make);
  SetAscii(data, EXIF_IFD_0, EXIF_TAG_MODEL, exif.model);
  SetAscii(data, EXIF_IFD_EXIF, EXIF_TAG_DATE_TIME_ORIGINAL,
           exif.date_time_original);
  if (!exif.subsec_time_original.empty()) {
    SetAscii(data, EXIF_IFD_EXIF, EXIF_TAG_SUB_SEC_TIME_ORIGINAL,
             exif.subsec_time_original);
  }
  unsigned char* block = nullptr;
  unsigned int size = 0;
  exif_data_save_data(data, &block, &size);
  exif_data_unref(data);
  if (!block || size + 2 > 0xFFFF) {
    std::free(block);
    throw ConfigError("jpeg: could not build the EXIF block");
  }
  std::string out;
  out.reserve(jpeg.size() + size + 4);
  out.append(reinterpret_cast<const char*>(jpeg.data()), 2);  // SOI.
  const unsigned int len = size + 2;
  out.push_back(static_cast<char>(0xFF));
  out.push_back(static_cast<char>(0xE1));
  out.push_back(static_cast<char>(len >> 8));
  out.push_back(static_cast<char>(len & 0xFF));
  out.append(reinterpret_cast<const char*>(block), size);
  out.append(reinterpret_cast<const char*>(jpeg.data()) + 2, jpeg.size() - 2);
  std::free(block);
  return out;
}

std::optional<std::string> ReadExifDateTimeOriginal(const std::string& jpeg) {
  ExifData* data = exif_data_new_from_data(
      reinterpret_cast<const unsigned char*>(jpeg.data()),
      static_cast<unsigned int>(jpeg.size()));
  if (!data) return std::nullopt;
  std::optional<std::string> result;
  ExifEntry* entry = exif_content_get_entry(data->ifd[EXIF_IFD_EXIF],
                                            EXIF_TAG_DATE_TIME_ORIGINAL);
  if (entry && entry->format == EXIF_FORMAT_ASCII && entry->size > 0) {
    result = std::string(
        reinterpret_cast<const char*>(entry->data),
        strnlen(reinterpret_cast<const char*>(entry->data), entry->size));
  }
  exif_data_unref(data);
  return result;
}

std::string ExifDateTime(double unix_time_s) {
  const std::time_t t = static_cast<std::time_t>(std::floor(unix_time_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y:%m:%d %H:%M:%S", &tm);
  return buf;
}

std::string ExifSubsec(double unix_time_s) {
  const int ms = static_cast<int>(
      std::floor((unix_time_s - std::floor(unix_time_s)) * 1000.0));
  char buf[8];
  std::snprintf(buf, sizeof(buf), "%03d", ms);
  return buf;
}

}  // namespace vl::synth
