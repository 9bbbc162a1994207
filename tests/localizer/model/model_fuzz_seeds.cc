// Writes the seed corpus of model_loader_fuzzer: small valid .vlm files,
// whole and as bare payloads (the fuzzer also tries each input behind a
// valid header), so that mutations start from well-formed models.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "localizer/model/model.h"
#include "tests/localizer/model/test_util.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: model_fuzz_seeds CORPUS_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  int n = 0;
  for (const int points : {0, 1, 3}) {
    for (const int per_point : {1, 2}) {
      const std::string bytes = vl::SerializeModel(
          vl::testing::MakeRandomModel(points, per_point, 7 + n));
      const std::string name = "seed" + std::to_string(n++);
      std::ofstream(dir / (name + ".vlm"), std::ios::binary) << bytes;
      std::ofstream(dir / (name + ".payload"), std::ios::binary)
          << bytes.substr(vl::kModelHeaderBytes);
    }
  }
  std::cout << "wrote " << 2 * n << " seeds to " << dir.string() << "\n";
  return 0;
}
