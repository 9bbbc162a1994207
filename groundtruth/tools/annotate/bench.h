#pragma once

#include <string>

namespace vl::annotate {

struct BenchArgs {
  std::string dataset;  // dataset.yaml written by vl-synth.
  int threads = 0;
};

// Runs clicks, constant-pace ground truth, marks and align on a synthetic
// dataset and prints their errors against the generator's truth files.
int RunBench(const BenchArgs& args);

}  // namespace vl::annotate
