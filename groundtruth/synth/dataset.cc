#include "groundtruth/synth/dataset.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include "groundtruth/synth/audio.h"
#include "groundtruth/synth/gps.h"
#include "groundtruth/synth/jpeg_exif.h"
#include "groundtruth/synth/trajectory.h"
#include "groundtruth/synth/video_writer.h"
#include "localizer/base/bounded_queue.h"
#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"
#include "localizer/dataset/manifest.h"
#include "localizer/geo/geodesy.h"
#include "localizer/geometry/camera.h"
#include "localizer/geometry/tum.h"

namespace vl::synth {
namespace {

namespace fs = std::filesystem;

// Unix time of the survey's start (a June afternoon, UTC: daylight, and GPX
// and EXIF times of a plausible recording); the marks survey comes later.
constexpr double kEpochUnixS = 1718460000.0;
constexpr double kMarksStartS = 900.0;
constexpr double kDegToRad = std::numbers::pi / 180.0;

uint64_t Mix(uint64_t x) {
  // SplitMix64 finaliser: decorrelates seeds derived from small integers.
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t SubSeed(uint64_t seed, uint64_t stream, uint64_t index = 0) {
  return Mix(Mix(Mix(seed) ^ stream) ^ index);
}

// tx,ty,tz,qx,qy,qz,qw of a pose.
std::vector<std::string> PoseFields(const Rigid3d& p) {
  const Eigen::Quaterniond& q = p.rotation;
  return {FormatFixed(p.translation.x(), 9),
          FormatFixed(p.translation.y(), 9),
          FormatFixed(p.translation.z(), 9),
          FormatFixed(q.x(), 12),
          FormatFixed(q.y(), 12),
          FormatFixed(q.z(), 12),
          FormatFixed(q.w(), 12)};
}

// One continuous video to render: its motion, look and soundtrack.
struct VideoPlan {
  std::string name;  // "survey", "same-day", "different-day".
  std::string stem;  // File name stem.
  Motion motion;
  Appearance appearance;
  bool audio_clicks = false;
  uint64_t stream = 0;  // Seed stream of this sequence.
};

struct Photo {
  std::string file;  // Name inside marks/.
  int mark = 0;
  double t = 0.0;  // Seconds from the start of the marks survey.
  Rigid3d world_from_cam;
  bool duplicate = false;
};

void WritePointsCsv(const fs::path& path, const std::vector<WorldPoint>& pts) {
  CsvWriter csv({"id", "x", "y", "z"});
  for (const WorldPoint& p : pts) {
    csv.AddRow({p.id, FormatFixed(p.position.x(), 6),
                FormatFixed(p.position.y(), 6),
                FormatFixed(p.position.z(), 6)});
  }
  csv.Write(path);
}

void WriteControlPointsCsv(const fs::path& path, const World& world) {
  const EnuFrame enu(world.geo_origin);
  CsvWriter csv({"id", "x", "y", "z", "lat", "lon", "alt"});
  for (const WorldPoint& p : world.control_points) {
    const GeoPoint g = enu.ToGeo(p.position);
    csv.AddRow({p.id, FormatFixed(p.position.x(), 6),
                FormatFixed(p.position.y(), 6), FormatFixed(p.position.z(), 6),
                FormatFixed(g.lat, 10), FormatFixed(g.lon, 10),
                FormatFixed(g.alt, 4)});
  }
  csv.Write(path);
}

void WritePathCsv(const fs::path& path, const std::vector<Eigen::Vector3d>& r) {
  CsvWriter csv({"x", "y", "z"});
  for (const Eigen::Vector3d& p : r) {
    csv.AddRow(
        {FormatFixed(p.x(), 6), FormatFixed(p.y(), 6), FormatFixed(p.z(), 6)});
  }
  csv.Write(path);
}

void WriteGps(const fs::path& path, const World& world, const Trajectory& truth,
              uint64_t seed) {
  GpsOptions gps;
  gps.seed = seed;
  const std::vector<GpsFix> fixes = SimulateGps(truth, gps);
  const EnuFrame enu(world.geo_origin);
  GpxTrack track;
  track.name = "survey";
  for (const GpsFix& f : fixes) {
    track.points.push_back({enu.ToGeo(f.position), kEpochUnixS + f.t});
  }
  WriteGpx(path, track);
}

// The phone's GPS log: it starts gps_offset_s before the video (the phone
// standing at the start), with consumer-grade error and a reported accuracy
// per fix.
void WritePhoneGps(const fs::path& path, const World& world,
                   const Trajectory& truth, const PhoneOptions& phone,
                   uint64_t seed) {
  Trajectory logged = truth;
  StampedPose before = truth.front();
  before.t = truth.front().t - phone.gps_offset_s;
  logged.insert(logged.begin(), before);
  GpsOptions gps;
  gps.seed = seed;
  gps.horizontal_rms_m = phone.gps_horizontal_rms_m;
  gps.vertical_sigma_m = phone.gps_vertical_sigma_m;
  const std::vector<GpsFix> fixes = SimulateGps(logged, gps);
  std::mt19937_64 rng(Mix(seed));
  std::uniform_real_distribution<double> spread(0.8, 1.3);
  const EnuFrame enu(world.geo_origin);
  GpxTrack track;
  track.name = "phone";
  for (const GpsFix& f : fixes) {
    GpxPoint point{enu.ToGeo(f.position), kEpochUnixS + f.t};
    point.accuracy_m = phone.gps_horizontal_rms_m * spread(rng);
    point.hdop = point.accuracy_m / 4.0;
    track.points.push_back(point);
  }
  WriteGpx(path, track);
}

// The survey video's creation time as the phone stamps it: its start on GPS
// time, by the phone's clock, in whole seconds.
int64_t PhoneCreationTime(double video_start_s, const PhoneOptions& phone) {
  return static_cast<int64_t>(
      std::floor(kEpochUnixS + video_start_s + phone.clock_error_s));
}

// What the phone preset knows that its user does not (docs/dataset.md).
void WritePhoneTruth(const fs::path& path, const PhoneOptions& phone,
                     const Trajectory& survey) {
  double largest = 0.0;
  for (std::size_t i = 1; i < survey.size(); ++i) {
    largest = std::max(largest, survey[i].t - survey[i - 1].t);
  }
  std::ostringstream out;
  out << "# vl-synth --phone: the recording's true parameters\n"
      << "gps_offset_s: " << FormatFixed(phone.gps_offset_s, 3) << "\n"
      << "gps_horizontal_rms_m: " << FormatFixed(phone.gps_horizontal_rms_m, 3)
      << "\n"
      << "clock_error_s: " << FormatFixed(phone.clock_error_s, 3) << "\n"
      << "survey_creation_time: "
      << FormatIsoTime(
             static_cast<double>(PhoneCreationTime(survey.front().t, phone)))
      << "\n"
      << "rotation_deg: " << phone.rotation_deg << "\n"
      << "rolling_shutter_readout_s: " << FormatFixed(phone.readout_s, 4)
      << "\n"
      << "exposure_fraction: " << FormatFixed(phone.exposure_fraction, 3)
      << "\n"
      << "survey_largest_frame_interval_s: " << FormatFixed(largest, 6) << "\n"
      << "calibration_video: calibration.mp4\n"
      << "calibration_board: " << kPhoneBoard << "\n";
  WriteFileAtomic(path, out.str());
}

// Clicks truth: one row per click sound; a double press gives two rows with
// the same landmark index.
void WriteClickTruthCsv(const fs::path& path,
                        const std::vector<Click>& clicks) {
  CsvWriter csv({"index", "t"});
  for (const Click& c : clicks) {
    csv.AddRow({std::to_string(c.index), FormatFixed(c.t, 6)});
  }
  csv.Write(path);
}

std::vector<double> LandmarkPassTimes(const World& world, const Motion& m) {
  std::vector<double> times;
  for (const WorldPoint& lm : world.landmarks) {
    const double s = ProjectOntoRoute(m.route, m.arc_length, lm.position);
    // Landmarks outside the walked stretch are never passed.
    times.push_back(s < m.start_s || s > m.end_s ? -1e9
                                                 : TimeAtArcLength(m, s));
  }
  return times;
}

class Generator {
 public:
  Generator(const DatasetOptions& options, const fs::path& out,
            ThreadPool* pool, const ProgressCallback& progress,
            const FrameHook& hook)
      : o_(options), out_(out), pool_(pool), progress_(progress), hook_(hook) {}

  DatasetResult Run();

 private:
  void PrepareFolder();
  std::vector<VideoPlan> PlanVideos() const;
  Trajectory RenderVideo(const VideoPlan& plan);
  Trajectory FrameTruth(const VideoPlan& plan) const;
  VideoWriterOptions WriterOptions() const;
  Image RenderFrame(const VideoPlan& plan, const StampedPose& pose,
                    std::size_t index) const;
  void SetUpCameras();
  Trajectory RenderMarks(const std::vector<Photo>& photos);
  std::vector<Photo> PlanMarks(std::vector<int>* skipped) const;
  void WriteMarksTruth(const std::vector<Photo>& photos,
                       const std::vector<int>& skipped) const;

  const DatasetOptions& o_;
  fs::path out_;
  ThreadPool* pool_;
  const ProgressCallback& progress_;
  const FrameHook& hook_;
  std::optional<World> world_;
  std::optional<Renderer> renderer_;
  Camera camera_;  // Of the rendered frames (the phone's: stored, sensor).
  Camera photo_camera_;  // Of the chalk-mark photos (upright).
  Rigid3d upright_from_sensor_;
  DatasetResult result_;
};

void Generator::PrepareFolder() {
  if (fs::exists(out_) && !fs::is_directory(out_)) {
    throw FileError(out_.string(), "exists and is not a folder");
  }
  if (fs::exists(out_ / "dataset.yaml") && !o_.force) {
    throw FileError(out_.string(),
                    "already holds a dataset (pass --force to overwrite)");
  }
  EnsureWritableDirectory(out_);
  // Photos of an earlier run would otherwise mix with this run's.
  fs::remove_all(out_ / "marks");
  if (!o_.survey_only) fs::create_directories(out_ / "marks");
}

// The rendered frames' camera and camera.yaml: the pinhole of hfov_deg, or
// the phone's lens (its stored frames rendered, its upright frames' truth in
// camera_true.yaml, camera.yaml the nominal camera) and calibration video.
void Generator::SetUpCameras() {
  if (!o_.phone) {
    const double fx = 0.5 * o_.width / std::tan(0.5 * o_.hfov_deg * kDegToRad);
    camera_ = Camera::Pinhole(o_.width, o_.height, fx, fx, 0.5 * (o_.width - 1),
                              0.5 * (o_.height - 1));
    photo_camera_ = camera_;
    WriteCameraYaml(out_ / "camera.yaml", camera_);
    return;
  }
  const PhoneOptions& p = o_.phone_options;
  camera_ = PhoneSensorCamera(o_.width, o_.height, o_.hfov_deg, p);
  upright_from_sensor_ = UprightFromSensor(p.rotation_deg);
  photo_camera_ = camera_.RotatedClockwise(p.rotation_deg);
  WriteCameraYaml(out_ / "camera_true.yaml", photo_camera_);
  WriteCameraYaml(out_ / "camera.yaml", NominalCamera(photo_camera_, p));
  if (o_.survey_only) return;
  const long frames = WriteCalibrationVideo(out_ / "calibration.mp4", camera_,
                                            o_.fps, p, SubSeed(o_.seed, 500));
  spdlog::info("vl-synth: calibration video of {} frames", frames);
}

std::vector<VideoPlan> Generator::PlanVideos() const {
  const World& w = *world_;
  auto base = [&](uint64_t stream) {
    return o_.vehicle ? VehicleMotion(SubSeed(o_.seed, stream))
                      : WalkMotion(SubSeed(o_.seed, stream));
  };
  std::mt19937_64 rng(SubSeed(o_.seed, 100));
  std::uniform_real_distribution<double> offset(0.3, 1.0);
  const double side = std::uniform_int_distribution<int>(0, 1)(rng) ? 1 : -1;

  std::vector<VideoPlan> plans;
  VideoPlan survey;
  survey.name = "survey";
  survey.stem = "survey";
  survey.stream = 1;
  survey.motion = MakeMotion(w.route, base(1));
  // The phone's user clicks at the landmarks on the survey too, for
  // vl-build --align distance.
  survey.audio_clicks = o_.phone;
  plans.push_back(survey);
  if (o_.survey_only) return plans;

  VideoPlan same;
  same.name = "same-day";
  same.stem = "query_same_day";
  same.stream = 2;
  MotionOptions m2 = base(2);
  m2.lateral_offset_m = side * offset(rng);
  m2.height_m -= 0.12;
  m2.speed_mps *= 0.9;
  same.motion = MakeMotion(w.route, m2);
  same.audio_clicks = true;
  plans.push_back(same);

  VideoPlan diff;
  diff.name = "different-day";
  diff.stem = "query_different_day";
  diff.stream = 3;
  MotionOptions m3 = base(3);
  m3.lateral_offset_m = -side * offset(rng);
  m3.height_m += 0.1;
  m3.speed_mps *= 1.1;
  diff.motion = MakeMotion(w.route, m3);
  diff.audio_clicks = true;
  diff.appearance.gain = 0.75;
  diff.appearance.gamma = 1.15;
  diff.appearance.color_temperature_k = 4800.0;
  diff.appearance.sun_direction =
      Eigen::Vector3d(-0.55, 0.25, 0.8).normalized();
  diff.appearance.alternate_content = true;
  plans.push_back(diff);
  return plans;
}

// The truth of every frame: at t = index / fps, or the phone's frame times.
Trajectory Generator::FrameTruth(const VideoPlan& plan) const {
  if (!o_.phone) return SampleMotion(plan.motion, o_.fps);
  Trajectory poses;
  for (const double t :
       PhoneFrameTimes(plan.motion.duration_s, o_.fps, o_.phone_options,
                       SubSeed(o_.seed, plan.stream, 11))) {
    StampedPose pose;
    pose.t = t;
    pose.world_from_cam = PoseAt(plan.motion, t);
    poses.push_back(pose);
  }
  return poses;
}

VideoWriterOptions Generator::WriterOptions() const {
  VideoWriterOptions vo;
  vo.width = o_.width;
  vo.height = o_.height;
  vo.fps = o_.fps;
  vo.crf = o_.crf;
  vo.gop_frames = std::max(1, static_cast<int>(std::lround(o_.fps)));
  if (o_.phone) {
    const PhoneOptions& p = o_.phone_options;
    vo.max_bitrate_kbps =
        std::max(100, static_cast<int>(p.bits_per_pixel * o_.width * o_.height *
                                       o_.fps / 1000.0));
    vo.timescale = p.timescale;
    vo.rotation_deg = p.rotation_deg;
  }
  return vo;
}

// One video frame: the motion blurred over the shutter's opening; the
// phone's rows read out over readout_s (the truth pose that of its middle
// row), its gain drifting.
Image Generator::RenderFrame(const VideoPlan& plan, const StampedPose& pose,
                             std::size_t index) const {
  // The renderer scales the frame-interval path by its motion_blur.
  const double half_shutter = 0.5 / o_.fps;
  const uint64_t noise_seed = SubSeed(o_.seed, plan.stream, 1000 + index);
  const double t = pose.t;
  if (!o_.phone) {
    return renderer_->Render(camera_, pose.world_from_cam,
                             PoseAt(plan.motion, t - half_shutter),
                             PoseAt(plan.motion, t + half_shutter),
                             plan.appearance, noise_seed, pool_);
  }
  const PhoneOptions& p = o_.phone_options;
  const auto sensor_at = [&](double at) {
    return PoseAt(plan.motion, at) * upright_from_sensor_;
  };
  std::vector<ExposurePose> bands;
  for (int k = 0; k < p.shutter_bands; ++k) {
    const double tk = t + p.readout_s * ((k + 0.5) / p.shutter_bands - 0.5);
    bands.push_back({sensor_at(tk), sensor_at(tk - half_shutter),
                     sensor_at(tk + half_shutter)});
  }
  Appearance appearance = plan.appearance;
  appearance.gain *= ExposureGain(t, p, static_cast<double>(plan.stream));
  return renderer_->RenderRollingShutter(camera_, bands, appearance, noise_seed,
                                         pool_);
}

Trajectory Generator::RenderVideo(const VideoPlan& plan) {
  const Trajectory poses = FrameTruth(plan);
  VideoWriterOptions vo = WriterOptions();
  if (o_.phone && plan.name == "survey") {
    vo.creation_time_unix_s =
        PhoneCreationTime(poses.front().t, o_.phone_options);
  }
  std::optional<Soundtrack> sound;
  if (plan.audio_clicks) {
    AudioOptions ao;
    ao.seed = SubSeed(o_.seed, plan.stream, 7);
    ao.step_hz = plan.motion.options.step_hz;
    if (o_.vehicle) ao.footstep_level = 0.0;
    const double duration =
        o_.phone ? poses.back().t + 1.0 / o_.fps : poses.size() / o_.fps;
    sound = SynthesizeSoundtrack(duration,
                                 LandmarkPassTimes(*world_, plan.motion), ao);
    vo.audio_sample_rate = sound->sample_rate;
  }
  VideoWriter writer(out_ / (plan.stem + ".mp4"), vo);
  if (sound) writer.SetAudio(std::move(sound->samples));

  // The encoder runs beside the renderer, a few frames behind.
  BoundedQueue<std::pair<Image, double>> queue(4);
  std::exception_ptr encode_error;
  std::thread encoder([&] {
    try {
      while (std::optional<std::pair<Image, double>> frame = queue.Pop()) {
        if (o_.phone) {
          writer.WriteFrame(frame->first, frame->second);
        } else {
          writer.WriteFrame(frame->first);
        }
      }
    } catch (...) {
      encode_error = std::current_exception();
      queue.Close();
    }
  });
  ProgressMeter meter("render " + plan.name, static_cast<long>(poses.size()),
                      progress_);
  try {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      Image frame = RenderFrame(plan, poses[i], i);
      if (hook_) {
        const Rigid3d rendered =
            o_.phone ? poses[i].world_from_cam * upright_from_sensor_
                     : poses[i].world_from_cam;
        hook_(plan.name, static_cast<long>(i), rendered, frame);
      }
      if (!queue.Push({std::move(frame), poses[i].t})) break;
      meter.Update(static_cast<long>(i + 1));
    }
  } catch (...) {
    queue.Close();
    encoder.join();
    throw;
  }
  queue.Close();
  encoder.join();
  if (encode_error) std::rethrow_exception(encode_error);
  writer.Finish();
  WriteTum(out_ / (plan.stem + "_gt.txt"), poses,
           "vl-synth " + plan.name +
               (o_.phone ? ": world_from_cam of every upright frame at its "
                           "presentation time (its middle row's)"
                         : ": world_from_cam of every frame, t = "
                           "index / fps"));
  if (sound) {
    WriteClickTruthCsv(out_ / (plan.stem + "_clicks.csv"), sound->clicks);
  }
  result_.frames += static_cast<long>(poses.size());
  return poses;
}

std::vector<Photo> Generator::PlanMarks(std::vector<int>* skipped) const {
  const std::vector<Eigen::Vector3d>& route = world_->route;
  const std::vector<double> s = RouteArcLengths(route);
  const int marks =
      static_cast<int>(std::floor(s.back() / o_.mark_spacing_m)) + 1;
  std::mt19937_64 rng(SubSeed(o_.seed, 200));
  std::normal_distribution<double> normal(0.0, 1.0);
  // One skipped mark and one photographed twice, away from the ends.
  const int skip =
      std::uniform_int_distribution<int>(1, std::max(1, marks - 2))(rng);
  int dup = std::uniform_int_distribution<int>(1, std::max(1, marks - 2))(rng);
  if (dup == skip) dup = skip + 1 < marks ? skip + 1 : skip - 1;
  skipped->assign(1, skip);

  std::vector<Photo> photos;
  double t = 0.0;
  for (int k = 0; k < marks; ++k) {
    if (k > 0) t += o_.mark_spacing_m / 0.5 + 0.5 * std::abs(normal(rng));
    if (k == skip) continue;
    const double sk = k * o_.mark_spacing_m;
    const Eigen::Vector3d mark = RoutePoint(route, s, sk);
    const Eigen::Vector3d heading = RouteHeading(route, s, sk);
    const int shots = k == dup ? 2 : 1;
    for (int j = 0; j < shots; ++j) {
      Photo p;
      p.mark = k;
      p.t = t + j * (1.0 + 0.5 * std::abs(normal(rng)));
      p.duplicate = j > 0;
      // Hand-held over the mark: a few cm and degrees of jitter.
      const Eigen::Vector3d c =
          mark + Eigen::Vector3d(0.03 * normal(rng), 0.03 * normal(rng),
                                 1.5 + 0.02 * normal(rng));
      const Eigen::Quaterniond q =
          LookAlong(heading, 2.0 * kDegToRad * normal(rng),
                    (-5.0 + 1.5 * normal(rng)) * kDegToRad,
                    1.5 * kDegToRad * normal(rng));
      p.world_from_cam = Rigid3d(q, c);
      char name[32];
      std::snprintf(name, sizeof(name), "IMG_%04d.jpg",
                    static_cast<int>(photos.size()) + 1);
      p.file = name;
      photos.push_back(p);
    }
    t = photos.back().t;
  }
  return photos;
}

Trajectory Generator::RenderMarks(const std::vector<Photo>& photos) {
  ProgressMeter meter("render marks", static_cast<long>(photos.size()),
                      progress_);
  Trajectory gt;
  std::ostringstream times;
  const Appearance appearance;
  for (std::size_t i = 0; i < photos.size(); ++i) {
    const Photo& p = photos[i];
    const Image image = renderer_->Render(
        photo_camera_, p.world_from_cam, p.world_from_cam, p.world_from_cam,
        appearance, SubSeed(o_.seed, 4, 1000 + i), pool_);
    if (hook_) hook_("marks", static_cast<long>(i), p.world_from_cam, image);
    PhotoExif exif;
    const double unix_t = kEpochUnixS + kMarksStartS + p.t;
    exif.date_time_original = ExifDateTime(unix_t);
    exif.subsec_time_original = ExifSubsec(unix_t);
    WriteFileAtomic(out_ / "marks" / p.file,
                    EncodeJpegWithExif(image, o_.jpeg_quality, exif));
    StampedPose sp;
    sp.t = p.t;
    sp.world_from_cam = p.world_from_cam;
    gt.push_back(sp);
    times << FormatFixed(p.t, 6) << "\n";
    meter.Update(static_cast<long>(i + 1));
  }
  WriteFileAtomic(out_ / "marks_times.txt", times.str());
  WriteTum(out_ / "marks_gt.txt", gt,
           "vl-synth marks: world_from_cam of every photo, t from "
           "marks_times.txt");
  result_.photos = static_cast<long>(photos.size());
  return gt;
}

void Generator::WriteMarksTruth(const std::vector<Photo>& photos,
                                const std::vector<int>& skipped) const {
  const std::vector<double> s = RouteArcLengths(world_->route);
  CsvWriter csv({"photo", "mark", "distance_m", "x", "y", "z", "tx", "ty", "tz",
                 "qx", "qy", "qz", "qw", "note"});
  // photo, then mark..z of mark k, then the pose fields and the note.
  const auto row = [&](const std::string& photo, int k,
                       std::vector<std::string> pose, const std::string& note) {
    const double d = k * o_.mark_spacing_m;
    const Eigen::Vector3d m = RoutePoint(world_->route, s, d);
    std::vector<std::string> fields = {photo,
                                       std::to_string(k),
                                       FormatFixed(d, 6),
                                       FormatFixed(m.x(), 6),
                                       FormatFixed(m.y(), 6),
                                       FormatFixed(m.z(), 6)};
    fields.insert(fields.end(), pose.begin(), pose.end());
    fields.push_back(note);
    csv.AddRow(fields);
  };
  const std::vector<std::string> no_pose(7);
  std::size_t next = 0;
  for (const Photo& p : photos) {
    for (; next < skipped.size() && skipped[next] < p.mark; ++next) {
      row("", skipped[next], no_pose, "skipped");
    }
    row(p.file, p.mark, PoseFields(p.world_from_cam),
        p.duplicate ? "duplicate" : "ok");
  }
  for (; next < skipped.size(); ++next) {
    row("", skipped[next], no_pose, "skipped");
  }
  csv.Write(out_ / "marks_truth.csv");
}

DatasetResult Generator::Run() {
  const auto start = std::chrono::steady_clock::now();
  o_.Check();
  PrepareFolder();
  WorldOptions wo;
  wo.type = o_.world;
  wo.seed = o_.seed;
  wo.length_m = o_.length_m;
  wo.aliased = o_.aliased;
  world_ = MakeWorld(wo);
  RenderOptions render = o_.render;
  if (o_.phone) render.motion_blur = o_.phone_options.exposure_fraction;
  renderer_.emplace(*world_, render);
  SetUpCameras();
  spdlog::info("vl-synth: {} world, {:.0f} m, {}x{} at {} fps, seed {}",
               world_->name, o_.length_m, o_.width, o_.height, o_.fps, o_.seed);

  WritePointsCsv(out_ / "landmarks.csv", world_->landmarks);
  WriteControlPointsCsv(out_ / "control_points.csv", *world_);
  WritePathCsv(out_ / "path.csv", world_->route);

  DatasetManifest manifest;
  manifest.name = world_->name + "-" + FormatFixed(o_.length_m, 0) + "m";
  manifest.camera = out_ / "camera.yaml";
  manifest.geo_origin = world_->geo_origin;
  manifest.control_points = out_ / "control_points.csv";
  manifest.landmarks = out_ / "landmarks.csv";
  manifest.marks =
      MarksSurvey{out_ / "marks", o_.mark_spacing_m, out_ / "path.csv"};

  for (const VideoPlan& plan : PlanVideos()) {
    const Trajectory poses = RenderVideo(plan);
    Sequence seq;
    seq.name = plan.name;
    seq.video = out_ / (plan.stem + ".mp4");
    seq.fps = o_.fps;
    seq.ground_truth = out_ / (plan.stem + "_gt.txt");
    if (plan.name == "survey") {
      seq.gps = out_ / "survey.gpx";
      if (o_.phone) {
        WritePhoneGps(seq.gps, *world_, poses, o_.phone_options,
                      SubSeed(o_.seed, 300));
        WritePhoneTruth(out_ / "phone_truth.yaml", o_.phone_options, poses);
      } else {
        WriteGps(seq.gps, *world_, poses, SubSeed(o_.seed, 300));
      }
      manifest.survey = seq;
    } else {
      manifest.queries.push_back(seq);
    }
  }

  // Last, so that a dataset.yaml always describes a complete dataset.
  const auto finish = [&] {
    result_.manifest = out_ / "dataset.yaml";
    WriteDatasetManifest(result_.manifest, manifest);
    result_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    return result_;
  };
  if (o_.survey_only) {
    manifest.marks.reset();
    return finish();
  }
  std::vector<int> skipped;
  const std::vector<Photo> photos = PlanMarks(&skipped);
  RenderMarks(photos);
  WriteMarksTruth(photos, skipped);
  Sequence marks;
  marks.name = "marks";
  marks.video = out_ / "marks";
  marks.times = out_ / "marks_times.txt";
  marks.ground_truth = out_ / "marks_gt.txt";
  marks.kind = "intermittent";
  manifest.queries.push_back(marks);
  return finish();
}

}  // namespace

void DatasetOptions::Check() const {
  CheckOption(length_m >= 10.0 && length_m <= 2000.0,
              "synthetic dataset: length_m must be in [10, 2000]");
  CheckOption(
      width >= 16 && height >= 16 && width % 2 == 0 && height % 2 == 0 &&
          width <= 7680 && height <= 4320,
      "synthetic dataset: the size must be even, from 16x16 to 7680x4320");
  CheckOption(fps > 0.0 && fps <= 120.0,
              "synthetic dataset: fps must be in (0, 120]");
  CheckOption(!aliased || world == WorldType::kStreet,
              "synthetic dataset: only the street can be aliased");
  CheckOption(hfov_deg > 10.0 && hfov_deg < 150.0,
              "synthetic dataset: hfov_deg must be in (10, 150)");
  CheckOption(crf >= 0 && crf <= 51,
              "synthetic dataset: crf must be in [0, 51]");
  CheckOption(jpeg_quality >= 1 && jpeg_quality <= 100,
              "synthetic dataset: jpeg_quality must be in [1, 100]");
  CheckOption(mark_spacing_m > 0.1,
              "synthetic dataset: mark_spacing_m must be > 0.1");
  render.Check();
  if (phone) phone_options.Check();
}

void ApplyQuickPreset(DatasetOptions* options) {
  options->length_m = 15.0;
  options->width = 640;
  options->height = 360;
  options->fps = 10.0;
}

DatasetResult GenerateDataset(const DatasetOptions& options,
                              const fs::path& out_dir, ThreadPool* pool,
                              const ProgressCallback& progress,
                              const FrameHook& hook) {
  Generator generator(options, fs::absolute(out_dir), pool, progress, hook);
  return generator.Run();
}

}  // namespace vl::synth
