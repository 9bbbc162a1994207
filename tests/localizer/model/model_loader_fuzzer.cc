// libFuzzer target for the .vlm loader: every input must parse or throw
// FileError, without crashes, leaks or undefined behaviour. Each input is
// tried twice: as a whole file, and as a payload behind a valid header (so
// that the fuzzer is not stopped by the checksum). `./vl.sh fuzz [SECONDS]`
// builds it with clang, writes a seed corpus of valid models
// (model_fuzz_seeds) and runs it; CI runs it for 60 s.
#include <cstdint>
#include <cstring>
#include <string>

#include "localizer/base/error.h"
#include "localizer/model/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string raw(reinterpret_cast<const char*>(data), size);
  try {
    vl::ParseModel(raw, "fuzz");
  } catch (const vl::FileError&) {
  }
  std::string sealed(vl::kModelHeaderBytes, '\0');
  std::memcpy(sealed.data(), "VLMODEL\0", 8);
  const uint32_t version = vl::kModelVersion;
  const uint64_t payload = size;
  const uint32_t crc = vl::Crc32(data, size);
  std::memcpy(sealed.data() + 8, &version, 4);
  std::memcpy(sealed.data() + 16, &payload, 8);
  std::memcpy(sealed.data() + 24, &crc, 4);
  sealed += raw;
  try {
    const vl::Model model = vl::ParseModel(sealed, "fuzz");
    model.CheckConsistent();
  } catch (const vl::FileError&) {
  }
  return 0;
}
