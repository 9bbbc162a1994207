#pragma once

#include <memory>
#include <vector>

#include "localizer/base/thread_pool.h"
#include "localizer/features/keypoints.h"
#include "localizer/model/model.h"

namespace vl {

// A 2D-3D correspondence: query descriptor `query` matches model point `point`.
struct Match2D3D {
  int query = 0;          // Row of the query DescriptorMatrix.
  uint32_t point = 0;     // Index into Model::points.
  float distance = 0.0f;  // L2 descriptor distance.
  float ratio = 0.0f;     // distance / distance to the best other point.

  friend bool operator==(const Match2D3D&, const Match2D3D&) = default;
};

struct ModelIndexOptions {
  int trees = 4;    // Randomised kd-trees (count, >= 1).
  int checks = 64;  // Leaves visited per query (count, >= 1); speed vs recall.
  int neighbours = 4;  // Descriptors fetched per query (count, >= 2), so that
                       // the second best belongs to a different point when a
                       // point has several descriptors.
  unsigned seed = 1;   // For the trees' shuffles and split dimensions.

  void Check() const;
};

// Nearest-neighbour search of a model's descriptors (FLANN randomised
// kd-trees, OpenCV's copy, kept out of this header). Deterministic: one model
// and seed give one index, so one query gives the same matches in every run.
//
// The index is rebuilt on load rather than stored in the .vlm. Measured with
// model_index_benchmark (Release, CPU time on the shared 2-core machine, 4
// trees, random descriptors, one per point):
//                          20k descriptors    100k descriptors
//   load the .vlm           8 ms (3.2 MB)      41 ms (16.0 MB)
//   rebuild the index     111 ms             828 ms
//   load a stored index     3 ms (+0.87 MB)    22 ms (+4.03 MB)
// Storing would cut start-up by ~0.1-0.8 s but add ~40 bytes per descriptor,
// +30% on the 132 a descriptor costs, which works against the storage target
// (>= 12x); the localizer pays the rebuild once per session, before the first
// frame. Rebuilding also keeps the file format independent of FLANN's.
class ModelIndex {
 public:
  // Indexes model.descriptors (copied as floats); the model need not outlive
  // the index.
  explicit ModelIndex(const Model& model,
                      const ModelIndexOptions& options = {});
  ~ModelIndex();
  ModelIndex(const ModelIndex&) = delete;
  ModelIndex& operator=(const ModelIndex&) = delete;

  // For every query row, the nearest model point if it passes Lowe's ratio
  // test against the nearest descriptor of a different point (ratio in
  // (0, 1]). Queries are split over `pool` if given. Ordered by query row.
  std::vector<Match2D3D> Match(const DescriptorMatrix& query, double ratio,
                               ThreadPool* pool = nullptr) const;

  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vl
