#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "evaluation/bench/job.h"
#include "evaluation/bench/peer.h"
#include "evaluation/bench/scenario.h"
#include "evaluation/results/run_result.h"
#include "localizer/dataset/manifest.h"

namespace vl {

// The tools a sweep runs, each found and content-hashed once.
class ToolSet {
 public:
  // Tools are looked up in `dir` if given, else next to the running
  // executable, then on PATH.
  explicit ToolSet(std::filesystem::path dir);

  // The tool, or nullopt with *error saying where it was looked for.
  std::optional<ToolRef> Find(const std::string& name,
                              std::string* error) const;
  // Its content hash; "" when it is not found.
  std::string Hash(const std::string& name) const;

 private:
  std::filesystem::path dir_;
  mutable std::map<std::string, std::optional<ToolRef>> found_;
};

// A dataset as a job's input: its manifest and content hash (the job key of
// a synthetic dataset, a hash of the manifest otherwise).
struct DatasetInput {
  std::filesystem::path manifest;
  std::string hash;
  // Self-calibration: vl-build --refine-intrinsics, vl-localize
  // --model-camera.
  bool self_calibration = false;
};

// A model as a job's input.
struct ModelInput {
  std::filesystem::path file;
  std::string key;
};

// The jobs of a sweep, one builder per kind: each writes its command with
// the output folder as kJobOutToken and paths inside `bench_dir` relative to
// kBenchDirToken, and takes its key from that command (CommandJob).

// vl-synth --world W --out {out} --seed N [--quick] [--length-m M]
// [--size WxH] [--phone], into bench_dir/cache/datasets/NAME-KEY/.
Job SynthJob(const std::string& name, const SyntheticDataset& dataset,
             const ToolRef& synth, const std::filesystem::path& bench_dir);

// vl-data import video of the phone recording `synth` made (its survey,
// same-day and different-day videos, GPS, exact ground truth and the camera
// the dataset's import names), into bench_dir/cache/datasets/NAME-import-KEY/;
// it depends on job `synth_index`, `synth`.
Job ImportJob(const std::string& name, const SyntheticDataset& dataset,
              const Job& synth, int synth_index, const ToolRef& vl_data,
              const std::filesystem::path& bench_dir);

// vl-build of `dataset` with the build settings and compression, into
// bench_dir/cache/models/NAME-mfN-D-KEY/ (model.vlm, build.json).
Job BuildJob(const std::string& name, const DatasetInput& dataset,
             const BuildSettings& build, const Compression& compression,
             int threads, const ToolRef& vl_build,
             const std::filesystem::path& bench_dir);

// vl-localize of `query` against `model` with the run's cores and mode, into
// `dir` (trajectory.txt, frames.csv, timing.json, localize.log).
Job LocalizeJob(const std::string& name, const DatasetInput& dataset,
                const std::string& query, const ModelInput& model,
                const RunSettings& settings, const ToolRef& localize,
                const std::filesystem::path& dir,
                const std::filesystem::path& bench_dir);

// The COLMAP peer's survey map of `dataset` (in process: PlanPeerMap's
// commands), into bench_dir/cache/peer/NAME-KEY/.
Job PeerMapJob(const std::string& name, const DatasetManifest& dataset,
               const DatasetInput& input, const PeerOptions& options,
               const ToolRef& colmap, const std::filesystem::path& bench_dir);

// The peer's registration of `query` against the map of `map_job`, into
// the map's queries/QUERY/ (trajectory.txt, peer.json: the PeerResult
// without its errors).
Job PeerQueryJob(const DatasetManifest& dataset, const Sequence& query,
                 const Job& map_job, const PeerOptions& options,
                 const ToolRef& colmap);

}  // namespace vl
