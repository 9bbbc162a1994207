#include "localizer/model/model_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>

#include "localizer/base/error.h"
#include "localizer/base/opencv_interop.h"

namespace vl {

void ModelIndexOptions::Check() const {
  CheckOption(trees >= 1, "model index: trees must be >= 1");
  CheckOption(checks >= 1, "model index: checks must be >= 1");
  CheckOption(neighbours >= 2, "model index: neighbours must be >= 2");
}

struct ModelIndex::Impl {
  ModelIndexOptions options;
  std::vector<float> data;
  std::vector<uint32_t> point_of_row;
  std::unique_ptr<cvflann::KDTreeIndex<cvflann::L2<float>>> index;
};

ModelIndex::ModelIndex(const Model& model, const ModelIndexOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  model.CheckConsistent();
  impl_->options = options;
  const std::size_t rows = static_cast<std::size_t>(model.descriptors.rows());
  impl_->data.resize(rows * kDescriptorDim);
  for (std::size_t i = 0; i < rows * kDescriptorDim; ++i) {
    impl_->data[i] = static_cast<float>(model.descriptors.data()[i]);
  }
  impl_->point_of_row = model.descriptor_point;
  if (rows == 0) return;
  // OpenCV's copy of FLANN, not libflann: libflann 1.9 shuffles each tree's
  // points with a generator seeded from std::random_device, so two indexes of
  // one model differed and so did two runs of the localizer. OpenCV's draws
  // the shuffle and the split dimensions from the thread's cv::theRNG().
  ScopedOpenCvRng rng(options.seed);
  cvflann::Matrix<float> matrix(impl_->data.data(), rows, kDescriptorDim);
  impl_->index = std::make_unique<cvflann::KDTreeIndex<cvflann::L2<float>>>(
      matrix, cvflann::KDTreeIndexParams(options.trees));
  impl_->index->buildIndex();
}

ModelIndex::~ModelIndex() = default;

std::size_t ModelIndex::size() const { return impl_->point_of_row.size(); }

std::vector<Match2D3D> ModelIndex::Match(const DescriptorMatrix& query,
                                         double ratio, ThreadPool* pool) const {
  CheckOption(ratio > 0.0 && ratio <= 1.0, "match ratio must be in (0, 1]");
  const int n = static_cast<int>(query.rows());
  if (n == 0 || !impl_->index) return {};
  const int k = std::min<int>(impl_->options.neighbours,
                              static_cast<int>(impl_->point_of_row.size()));
  std::vector<float> qdata(static_cast<std::size_t>(n) * kDescriptorDim);
  for (std::size_t i = 0; i < qdata.size(); ++i) {
    qdata[i] = static_cast<float>(query.data()[i]);
  }
  std::vector<int> indices(static_cast<std::size_t>(n) * k, -1);
  std::vector<float> dists(static_cast<std::size_t>(n) * k, 0.0f);
  const cvflann::SearchParams params(impl_->options.checks);

  constexpr int kChunk = 256;
  const int chunks = (n + kChunk - 1) / kChunk;
  const auto search_chunk = [&](std::size_t c) {
    const int begin = static_cast<int>(c) * kChunk;
    const int count = std::min(kChunk, n - begin);
    const cvflann::Matrix<float> q(
        qdata.data() + static_cast<std::size_t>(begin) * kDescriptorDim, count,
        kDescriptorDim);
    cvflann::Matrix<int> idx(
        indices.data() + static_cast<std::size_t>(begin) * k, count, k);
    cvflann::Matrix<float> dst(
        dists.data() + static_cast<std::size_t>(begin) * k, count, k);
    impl_->index->knnSearch(q, idx, dst, k, params);
  };
  if (pool != nullptr) {
    pool->ParallelFor(0, chunks, search_chunk);
  } else {
    for (int c = 0; c < chunks; ++c) search_chunk(c);
  }

  std::vector<Match2D3D> matches;
  for (int i = 0; i < n; ++i) {
    const int* idx = indices.data() + static_cast<std::size_t>(i) * k;
    const float* dst = dists.data() + static_cast<std::size_t>(i) * k;
    if (idx[0] < 0) continue;
    const uint32_t best = impl_->point_of_row[idx[0]];
    // FLANN's L2 is squared.
    const float best_d = std::sqrt(std::max(dst[0], 0.0f));
    float second_d = std::numeric_limits<float>::infinity();
    for (int j = 1; j < k; ++j) {
      if (idx[j] < 0) break;
      if (impl_->point_of_row[idx[j]] != best) {
        second_d = std::sqrt(std::max(dst[j], 0.0f));
        break;
      }
    }
    // Only one point among the neighbours (or in the model): unambiguous.
    const float r =
        std::isfinite(second_d) && second_d > 0.0f ? best_d / second_d : 0.0f;
    if (r > ratio) continue;
    matches.push_back(Match2D3D{i, best, best_d, r});
  }
  return matches;
}

}  // namespace vl
