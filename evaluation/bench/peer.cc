#include "evaluation/bench/peer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "evaluation/bench/leave_one_out.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/geometry/camera.h"
#include "localizer/mapping/alignment.h"
#include "localizer/mapping/build_stages.h"
#include "localizer/sfm/colmap_commands.h"
#include "localizer/sfm/colmap_database.h"
#include "localizer/sfm/colmap_model.h"

namespace vl {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr char kSurveyFolder[] = "survey";

// Runs one COLMAP command with its output in `log`; returns the wall seconds,
// or sets *error (unless already set) when it fails.
double RunPeerColmap(const PeerOptions& options,
                     const std::vector<std::string>& args, const fs::path& log,
                     std::string* error) {
  const ColmapRunResult r = RunColmap(options.colmap, args, log);
  if (!r.ok && error->empty()) *error = r.error;
  return r.seconds;
}

// feature_extractor on the listed images, intrinsics fixed as vl-build fixes
// them.
std::vector<std::string> ExtractorArgs(const fs::path& db,
                                       const fs::path& images,
                                       const fs::path& list,
                                       const Camera& camera,
                                       const PeerOptions& options) {
  ColmapFeatureExtractorOptions e;
  e.database_path = db;
  e.image_path = images;
  e.image_list_path = list;
  e.camera = ToColmapCamera(camera);
  e.num_threads = options.threads;
  e.max_num_features = options.max_features;
  return ColmapFeatureExtractorArgs(e);
}

// Every step-th image of the sequence, named folder/<file name>.
std::vector<PeerImage> ListPeerImages(const Sequence& sequence,
                                      const std::string& folder, int step) {
  const std::vector<SequenceImage> images = ListSequenceImages(sequence);
  std::vector<PeerImage> listed;
  for (std::size_t i = 0; i < images.size(); i += step) {
    listed.push_back({folder + "/" + images[i].file.filename().string(),
                      images[i].t, images[i].file});
  }
  return listed;
}

// Links the images under root (a copy where links are not possible).
void LinkPeerImages(const std::vector<PeerImage>& images, const fs::path& root,
                    const std::string& folder) {
  fs::create_directories(root / folder);
  for (const PeerImage& image : images) {
    const fs::path link = root / image.name;
    std::error_code ec;
    if (!fs::exists(link)) fs::create_symlink(image.file, link, ec);
    if (ec) fs::copy_file(image.file, link);
  }
}

void WriteList(const fs::path& path, const std::vector<PeerImage>& images) {
  std::string text;
  for (const PeerImage& image : images) text += image.name + "\n";
  WriteFileAtomic(path, text);
}

std::vector<std::pair<std::string, double>> NamesAndTimes(
    const std::vector<PeerImage>& images) {
  std::vector<std::pair<std::string, double>> out;
  for (const PeerImage& image : images) out.push_back({image.name, image.t});
  return out;
}

// Runs `commands` in order until one fails; seconds[i] (when not null)
// receives command i's wall seconds, `before` runs ahead of each.
void RunCommands(const PeerOptions& options,
                 const std::vector<ColmapCommand>& commands,
                 const std::vector<double*>& seconds,
                 const std::function<void(std::size_t)>& before,
                 std::string* error) {
  for (std::size_t i = 0; i < commands.size() && error->empty(); ++i) {
    if (before) before(i);
    const double s =
        RunPeerColmap(options, commands[i].args, commands[i].log, error);
    if (i < seconds.size() && seconds[i]) *seconds[i] = s;
  }
}

// The largest sub-model of sparse/, converted to text into sparse_txt/N;
// returns its folder (empty if none) and its images.
fs::path LargestModel(const PeerOptions& options, const fs::path& sparse,
                      const fs::path& txt_root, const fs::path& log,
                      std::map<std::string, Rigid3d>* images,
                      std::string* error) {
  fs::path best;
  if (!fs::is_directory(sparse)) return best;
  for (const auto& entry : fs::directory_iterator(sparse)) {
    if (!entry.is_directory()) continue;
    const fs::path txt = txt_root / entry.path().filename();
    fs::create_directories(txt);
    std::string convert_error;
    RunPeerColmap(options, ColmapModelToTextArgs(entry.path(), txt), log,
                  &convert_error);
    if (!convert_error.empty()) {
      *error = convert_error;
      continue;
    }
    std::map<std::string, Rigid3d> found =
        ReadColmapImagesTxt(txt / "images.txt");
    if (found.size() > images->size()) {
      *images = std::move(found);
      best = entry.path();
    }
  }
  return best;
}

json MapJson(const PeerMap& m) {
  const Sim3d& s = m.world_from_model;
  return {{"ok", m.ok},
          {"error", m.error},
          {"model", m.model.string()},
          {"survey_images", m.survey_images},
          {"registered", m.registered},
          {"extract_s", m.extract_s},
          {"match_s", m.match_s},
          {"mapper_s", m.mapper_s},
          {"alignment_rms_m", m.alignment_rms_m},
          {"world_from_model",
           {{"scale", s.scale},
            {"rotation_xyzw",
             {s.rotation.x(), s.rotation.y(), s.rotation.z(), s.rotation.w()}},
            {"translation",
             {s.translation.x(), s.translation.y(), s.translation.z()}}}}};
}

PeerMap MapFromJson(const json& j, const fs::path& dir) {
  PeerMap m;
  m.dir = dir;
  m.ok = j.at("ok").get<bool>();
  m.error = j.at("error").get<std::string>();
  m.model = j.at("model").get<std::string>();
  m.survey_images = j.at("survey_images").get<int>();
  m.registered = j.at("registered").get<int>();
  m.extract_s = j.at("extract_s").get<double>();
  m.match_s = j.at("match_s").get<double>();
  m.mapper_s = j.at("mapper_s").get<double>();
  m.alignment_rms_m = j.at("alignment_rms_m").get<double>();
  const json& s = j.at("world_from_model");
  const auto& q = s.at("rotation_xyzw");
  const auto& t = s.at("translation");
  m.world_from_model =
      Sim3d(s.at("scale").get<double>(),
            Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(),
                               q[1].get<double>(), q[2].get<double>()),
            Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(),
                            t[2].get<double>()));
  return m;
}

}  // namespace

void PeerOptions::Check() const {
  CheckOption(!colmap.empty(), "peer: colmap executable must be set");
  CheckOption(threads >= 1, "peer: threads must be >= 1");
  CheckOption(max_features >= 100, "peer: max_features must be >= 100");
  CheckOption(overlap >= 1, "peer: overlap must be >= 1");
  CheckOption(frame_step >= 1, "peer: frame_step must be >= 1");
}

std::vector<std::pair<std::string, std::string>> PeerQueryPairs(
    const std::vector<std::pair<std::string, double>>& queries,
    const std::vector<std::pair<std::string, double>>& survey, int overlap,
    bool unordered) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& [query, t] : queries) {
    std::vector<std::pair<double, std::string>> by_gap;
    for (const auto& [name, ts] : survey) {
      by_gap.push_back({std::abs(ts - t), name});
    }
    std::stable_sort(
        by_gap.begin(), by_gap.end(),
        [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::size_t n = unordered
                              ? by_gap.size()
                              : std::min<std::size_t>(by_gap.size(), overlap);
    for (std::size_t i = 0; i < n; ++i) {
      pairs.push_back({query, by_gap[i].second});
    }
  }
  return pairs;
}

PeerMapPlan PlanPeerMap(const DatasetManifest& dataset, const fs::path& dir,
                        const PeerOptions& options) {
  PeerMapPlan plan;
  plan.survey =
      ListPeerImages(dataset.survey, kSurveyFolder, options.frame_step);
  const fs::path images = dir / "images", db = dir / "database.db";
  const std::vector<std::string> extract =
      ExtractorArgs(db, images, dir / "survey_list.txt",
                    MapperStartCamera(ReadCameraYaml(dataset.camera),
                                      options.refine_intrinsics),
                    options);
  ColmapSequentialMatcherOptions sequential;
  sequential.database_path = db;
  sequential.num_threads = options.threads;
  sequential.overlap = options.overlap;
  const std::vector<std::string> match =
      dataset.survey.kind == "intermittent"
          ? ColmapExhaustiveMatcherArgs({db, options.threads})
          : ColmapSequentialMatcherArgs(sequential);
  ColmapMapperCommand mapper;
  mapper.database_path = db;
  mapper.image_path = images;
  mapper.output_path = dir / "sparse";
  mapper.num_threads = options.threads;
  mapper.refine_intrinsics = options.refine_intrinsics;
  mapper.random_seed = options.seed;
  plan.commands = {{extract, dir / "extract.log"},
                   {match, dir / "match.log"},
                   {ColmapMapperArgs(mapper), dir / "mapper.log"}};
  return plan;
}

namespace {

// Aligns the registered survey images to the survey's ground truth.
void AlignPeerMap(const DatasetManifest& dataset,
                  const std::vector<PeerImage>& survey,
                  const std::map<std::string, Rigid3d>& registered,
                  PeerMap* m) {
  std::vector<TimedCentre> centres;
  for (std::size_t i = 0; i < survey.size(); ++i) {
    const auto it = registered.find(survey[i].name);
    if (it == registered.end()) continue;
    TimedCentre c;
    c.frame_index = static_cast<int>(i);
    c.t = survey[i].t;
    c.centre = it->second.translation;
    c.model_from_cam = it->second.rotation;
    centres.push_back(c);
  }
  const Trajectory gt = dataset.survey.ground_truth.empty()
                            ? Trajectory()
                            : ReadTum(dataset.survey.ground_truth);
  const AlignmentOptions alignment;
  const AlignmentResult a = AlignCentres(centres, gt, alignment.sim3,
                                         alignment.max_time_gap_s, "survey-gt");
  if (!a.ok) {
    m->error = "aligning COLMAP's map: " + a.message;
  } else {
    m->world_from_model = a.world_from_model;
    m->alignment_rms_m = a.rms_m;
  }
}

}  // namespace

PeerMap ReadPeerMap(const fs::path& dir) {
  const fs::path file = dir / "map.json";
  try {
    return MapFromJson(json::parse(ReadFile(file)), dir);
  } catch (const json::exception& e) {
    throw FileError(file.string(), e.what());
  }
}

PeerMap BuildPeerMap(const DatasetManifest& dataset, const fs::path& dir,
                     const PeerOptions& options) {
  options.Check();
  if (fs::exists(dir / "map.json")) {
    try {
      PeerMap cached = ReadPeerMap(dir);
      if (cached.ok) return cached;
    } catch (const Error& e) {
      spdlog::warn("remapping: {}", e.what());
    }
  }
  PeerMap m;
  m.dir = dir;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const PeerMapPlan plan = PlanPeerMap(dataset, dir, options);
  LinkPeerImages(plan.survey, dir / "images", kSurveyFolder);
  m.survey_images = static_cast<int>(plan.survey.size());
  WriteList(dir / "survey_list.txt", plan.survey);
  RunCommands(
      options, plan.commands, {&m.extract_s, &m.match_s, &m.mapper_s},
      [&](std::size_t i) {
        if (i == 2) fs::create_directories(dir / "sparse");
      },
      &m.error);
  std::map<std::string, Rigid3d> registered;
  if (m.error.empty()) {
    m.model = LargestModel(options, dir / "sparse", dir / "sparse_txt",
                           dir / "convert.log", &registered, &m.error);
    if (m.model.empty() && m.error.empty()) m.error = "COLMAP mapped nothing";
    if (!m.model.empty()) m.error.clear();
  }
  m.registered = static_cast<int>(registered.size());
  if (m.error.empty()) AlignPeerMap(dataset, plan.survey, registered, &m);
  m.ok = m.error.empty();
  WriteFileAtomic(dir / "map.json", MapJson(m).dump(2) + "\n");
  return m;
}

namespace {

// The camera the queries are registered with: the map's refined one when the
// mapper refined it. A job key's placeholder map has none on disk, so its
// plan names the dataset's camera; the key includes the map's own, which
// fixes the refined camera.
Camera QueryCamera(const DatasetManifest& dataset, const PeerMap& map,
                   const PeerOptions& options) {
  if (options.refine_intrinsics && fs::exists(map.model / "cameras.bin")) {
    return ReadColmapCamera(map.model);
  }
  return ReadCameraYaml(dataset.camera);
}

}  // namespace

PeerQueryPlan PlanPeerQuery(const DatasetManifest& dataset,
                            const Sequence& query, const PeerMap& map,
                            const fs::path& dir, const PeerOptions& options) {
  PeerQueryPlan plan;
  plan.queries = ListPeerImages(query, "query-" + query.name, 1);
  const std::vector<PeerImage> survey =
      ListPeerImages(dataset.survey, kSurveyFolder, options.frame_step);
  plan.pairs =
      PeerQueryPairs(NamesAndTimes(plan.queries), NamesAndTimes(survey),
                     options.overlap, dataset.survey.kind == "intermittent");
  const fs::path db = dir / "database.db";
  plan.commands = {
      {ExtractorArgs(db, map.dir / "images", dir / "query_list.txt",
                     QueryCamera(dataset, map, options), options),
       dir / "extract.log"},
      {ColmapMatchesImporterArgs({db, dir / "pairs.txt", options.threads}),
       dir / "match.log"},
      {ColmapImageRegistratorArgs(
           {db, map.model, dir / "registered", options.threads}),
       dir / "register.log"},
      {ColmapModelToTextArgs(dir / "registered", dir / "registered_txt"),
       dir / "convert.log"}};
  return plan;
}

PeerQueryResult LocalizePeerQuery(const DatasetManifest& dataset,
                                  const Sequence& query, const PeerMap& map,
                                  const fs::path& dir,
                                  const PeerOptions& options) {
  options.Check();
  PeerQueryResult r;
  if (!map.ok) {
    r.error = map.error;
    return r;
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  const PeerQueryPlan plan = PlanPeerQuery(dataset, query, map, dir, options);
  fs::copy_file(map.dir / "database.db", dir / "database.db");
  LinkPeerImages(plan.queries, map.dir / "images", "query-" + query.name);
  r.frames = static_cast<int>(plan.queries.size());
  WriteList(dir / "query_list.txt", plan.queries);
  std::string pairs_text;
  for (const auto& [a, b] : plan.pairs) pairs_text += a + " " + b + "\n";
  WriteFileAtomic(dir / "pairs.txt", pairs_text);
  RunCommands(
      options, plan.commands, {&r.extract_s, &r.match_s, &r.register_s},
      [&](std::size_t i) {
        if (i == 2) fs::create_directories(dir / "registered");
        if (i == 3) fs::create_directories(dir / "registered_txt");
      },
      &r.error);
  if (!r.error.empty()) return r;
  const std::map<std::string, Rigid3d> registered =
      ReadColmapImagesTxt(dir / "registered_txt" / "images.txt");
  for (const PeerImage& image : plan.queries) {
    const auto it = registered.find(image.name);
    if (it == registered.end()) continue;
    StampedPose p;
    p.t = image.t;
    p.world_from_cam = map.world_from_model.TransformPose(it->second);
    r.trajectory.push_back(p);
  }
  r.registered = static_cast<int>(r.trajectory.size());
  r.ok = true;
  return r;
}

}  // namespace vl
