#include "evaluation/bench/jobs.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "evaluation/results/result_json.h"
#include "localizer/base/csv.h"
#include "localizer/base/file_util.h"
#include "localizer/base/process.h"
#include "localizer/geometry/tum.h"

namespace vl {
namespace fs = std::filesystem;

namespace {

const std::string kOut = kJobOutToken;

// The key text of COLMAP commands: their arguments, in order.
std::vector<std::string> CommandArgs(const std::vector<ColmapCommand>& commands,
                                     const std::vector<PeerImage>& images) {
  std::vector<std::string> args;
  for (const PeerImage& image : images) {
    args.push_back("image " + image.name + " " + FormatThreshold(image.t));
  }
  for (const ColmapCommand& c : commands) {
    std::string line;
    for (const std::string& a : c.args) line += (line.empty() ? "" : " ") + a;
    args.push_back(line);
  }
  return args;
}

// The peer's result of one query, as the query job records it.
PeerResult PeerQueryRecord(const PeerMap& map, const PeerQueryResult& q) {
  PeerResult peer;
  peer.status = q.ok ? RunStatus::kOk : RunStatus::kFailed;
  peer.error = q.error;
  peer.survey_images = map.survey_images;
  peer.survey_registered = map.registered;
  peer.map_s = map.extract_s + map.match_s + map.mapper_s;
  peer.alignment_rms_m = map.alignment_rms_m;
  peer.frames = q.frames;
  peer.frames_with_pose = q.registered;
  peer.extract_s = q.extract_s;
  peer.match_s = q.match_s;
  peer.register_s = q.register_s;
  peer.time_per_frame_ms = q.ms_per_frame();
  return peer;
}

// Self-calibration, by the dataset (a self-calibrating import) or the
// scenario: the model's camera is refined, and the query uses it.
bool SelfCalibrated(const DatasetInput& dataset, const BuildSettings& build) {
  return dataset.self_calibration || build.refine_intrinsics;
}

}  // namespace

ToolSet::ToolSet(fs::path dir) : dir_(std::move(dir)) {}

std::optional<ToolRef> ToolSet::Find(const std::string& name,
                                     std::string* error) const {
  if (!found_.count(name)) {
    const fs::path path = name.find('/') != std::string::npos
                              ? fs::path(name)
                              : FindTool(name, dir_);
    std::optional<ToolRef> tool;
    if (!path.empty() && fs::exists(path)) {
      tool =
          ToolRef{path.filename().string(), path, ContentHash(ReadFile(path))};
    }
    found_[name] = tool;
  }
  if (!found_[name] && error) {
    *error = name + " not found " +
             (dir_.empty() ? std::string("next to vl-bench or on PATH")
                           : "in " + dir_.string());
  }
  return found_[name];
}

std::string ToolSet::Hash(const std::string& name) const {
  const std::optional<ToolRef> tool = Find(name, nullptr);
  return tool ? tool->hash : "";
}

Job SynthJob(const std::string& name, const SyntheticDataset& dataset,
             const ToolRef& synth, const fs::path& bench_dir) {
  std::vector<std::string> args = {"--world", dataset.world,
                                   "--out",   kOut,
                                   "--seed",  std::to_string(dataset.seed)};
  if (dataset.quick) args.push_back("--quick");
  if (dataset.length_m > 0) {
    args.insert(args.end(), {"--length-m", FormatThreshold(dataset.length_m)});
  }
  if (!dataset.size.empty()) args.insert(args.end(), {"--size", dataset.size});
  if (dataset.phone) args.push_back("--phone");
  Job job = CommandJob("dataset " + name, JobKind::kDataset, synth,
                       std::move(args), 0, {});
  job.output =
      bench_dir / "cache" / "datasets" / (SafeName(name) + "-" + job.key);
  job.log = kOut + "/synth.log";
  job.product = "dataset.yaml";
  return job;
}

Job ImportJob(const std::string& name, const SyntheticDataset& dataset,
              const Job& synth, int synth_index, const ToolRef& vl_data,
              const fs::path& bench_dir) {
  const auto in = [&](const std::string& file) {
    return BenchPath(synth.output / file, bench_dir);
  };
  std::vector<std::string> args = {
      "import",
      "video",
      in("survey.mp4"),
      "--out",
      kOut,
      "--query",
      "same-day=" + in("query_same_day.mp4"),
      "--query",
      "different-day=" + in("query_different_day.mp4"),
      "--gpx",
      in("survey.gpx"),
      "--ground-truth",
      "survey=" + in("survey_gt.txt"),
      "--ground-truth",
      "same-day=" + in("query_same_day_gt.txt"),
      "--ground-truth",
      "different-day=" + in("query_different_day_gt.txt")};
  if (dataset.import == "calibration") {
    // The board of vl-synth --phone's calibration video (docs/dataset.md).
    args.insert(args.end(), {"--calibration", in("calibration.mp4"), "--board",
                             "checkerboard:9x7:0.025"});
  } else {
    args.insert(args.end(), {"--camera", in("camera.yaml")});
  }
  if (dataset.rolling_shutter_s > 0.0) {
    args.insert(args.end(), {"--rolling-shutter-s",
                             FormatGeneral(dataset.rolling_shutter_s, 9)});
  }
  Job job = CommandJob("import " + name, JobKind::kDataset, vl_data,
                       std::move(args), 0, {synth.key});
  job.output = bench_dir / "cache" / "datasets" /
               (SafeName(name) + "-import-" + job.key);
  job.log = kOut + "/import.log";
  job.product = "dataset.yaml";
  job.depends_on = {synth_index};
  return job;
}

Job BuildJob(const std::string& name, const DatasetInput& dataset,
             const BuildSettings& build, const Compression& compression,
             int threads, const ToolRef& vl_build, const fs::path& bench_dir) {
  // Every point is seen in >= 1 frame, so min_frames 0 (the scenario's "no
  // filtering") is vl-build's 1.
  std::vector<std::string> args = {
      "--dataset",     BenchPath(dataset.manifest, bench_dir),
      "--out",         kOut + "/model.vlm",
      "--align",       build.align,
      "--frame-step",  std::to_string(build.frame_step),
      "--min-frames",  std::to_string(std::max(1, compression.min_frames)),
      "--descriptors", compression.descriptors,
      "--report",      kOut + "/build.json",
      "--threads",     std::to_string(threads)};
  if (build.window > 0) {
    args.insert(args.end(), {"--window", std::to_string(build.window)});
  }
  if (build.force) args.push_back("--force");
  if (SelfCalibrated(dataset, build)) {
    args.push_back("--refine-intrinsics");
  }
  if (!build.priors.empty())
    args.insert(args.end(), {"--priors", build.priors});
  if (build.prior_sigma_m > 0.0) {
    args.insert(args.end(),
                {"--prior-sigma-m", FormatThreshold(build.prior_sigma_m)});
  }
  if (!build.orient.empty())
    args.insert(args.end(), {"--orient", build.orient});
  if (!build.gps_offset.empty()) {
    args.insert(args.end(), {"--gps-offset", build.gps_offset});
  }
  if (build.sift_contrast > 0.0) {
    args.insert(args.end(),
                {"--sift-contrast", FormatThreshold(build.sift_contrast)});
  }
  if (build.ratio > 0.0) {
    args.insert(args.end(), {"--ratio", FormatThreshold(build.ratio)});
  }
  const std::string setting = CompressionName(compression);
  Job job = CommandJob("model " + name + " " + setting, JobKind::kModel,
                       vl_build, std::move(args), 0, {dataset.hash});
  job.output = bench_dir / "cache" / "models" /
               (SafeName(name) + "-" + setting + "-" + job.key);
  job.log = kOut + "/build.log";
  job.product = "model.vlm";
  return job;
}

Job LocalizeJob(const std::string& name, const DatasetInput& dataset,
                const std::string& query, const ModelInput& model,
                const RunSettings& settings, const ToolRef& localize,
                const fs::path& dir, const fs::path& bench_dir) {
  const std::string cores = std::to_string(settings.cores);
  std::vector<std::string> args = {
      "--model",       BenchPath(model.file, bench_dir),
      "--dataset",     BenchPath(dataset.manifest, bench_dir),
      "--query",       query,
      "--out",         kOut + "/trajectory.txt",
      "--diagnostics", kOut + "/frames.csv",
      "--timing",      kOut + "/timing.json",
      "--threads",     cores,
      "--cores",       cores};
  if (settings.mode == "realtime") args.push_back("--realtime");
  if (SelfCalibrated(dataset, settings.build)) {
    args.push_back("--model-camera");
  }
  if (!settings.gate.empty())
    args.insert(args.end(), {"--gate", settings.gate});
  // Only when set, so that the commands (and cache keys) of runs at
  // slowdown 1 and of the first repeat stay those they had without them.
  if (settings.slowdown != 1.0) {
    args.insert(args.end(), {"--slowdown", FormatThreshold(settings.slowdown)});
  }
  if (!settings.publish.empty()) {
    args.insert(args.end(), {"--publish", settings.publish});
  }
  if (settings.repeat > 0) {
    args.insert(args.end(), {"--seed", std::to_string(settings.repeat)});
  }
  Job job =
      CommandJob("run " + name, JobKind::kLocalize, localize, std::move(args),
                 settings.cores, {dataset.hash, model.key});
  job.output = dir;
  job.log = kOut + "/localize.log";
  return job;
}

Job PeerMapJob(const std::string& name, const DatasetManifest& dataset,
               const DatasetInput& input, const PeerOptions& options,
               const ToolRef& colmap, const fs::path& bench_dir) {
  const PeerMapPlan plan = PlanPeerMap(dataset, kOut, options);
  Job job;
  job.name = "peer map " + name;
  if (options.seed != 0) job.name += " seed " + std::to_string(options.seed);
  job.kind = JobKind::kPeerMap;
  job.tool = colmap.name;
  job.key =
      JobKey(colmap, CommandArgs(plan.commands, plan.survey), 0, {input.hash});
  job.output = bench_dir / "cache" / "peer" / (SafeName(name) + "-" + job.key);
  job.action = [dataset, options](const fs::path& out) {
    return BuildPeerMap(dataset, out, options).error;
  };
  return job;
}

Job PeerQueryJob(const DatasetManifest& dataset, const Sequence& query,
                 const Job& map_job, const PeerOptions& options,
                 const ToolRef& colmap) {
  PeerMap placeholder;
  placeholder.dir = "{map}";
  placeholder.model = "{map}/sparse/{model}";
  const PeerQueryPlan plan =
      PlanPeerQuery(dataset, query, placeholder, kOut, options);
  Job job;
  job.name = "peer query " + query.name + " on " + map_job.name;
  job.kind = JobKind::kPeerQuery;
  job.tool = colmap.name;
  std::vector<std::string> args = CommandArgs(plan.commands, plan.queries);
  for (const auto& [q, survey] : plan.pairs) {
    args.push_back("pair " + q + " " + survey);
  }
  job.key = JobKey(colmap, args, 0, {map_job.key});
  job.output = map_job.output / "queries" / SafeName(query.name);
  const fs::path map_dir = map_job.output;
  job.action = [dataset, query, options, map_dir](const fs::path& out) {
    const PeerMap map = ReadPeerMap(map_dir);
    const PeerQueryResult q =
        LocalizePeerQuery(dataset, query, map, out, options);
    if (q.ok) {
      WriteTum(out / "trajectory.txt", q.trajectory,
               "COLMAP image_registrator, aligned to the survey ground "
               "truth: world_from_cam");
    }
    WriteFileAtomic(out / "peer.json",
                    ToJson(PeerQueryRecord(map, q)).dump(2) + "\n");
    return q.error;
  };
  return job;
}

}  // namespace vl
