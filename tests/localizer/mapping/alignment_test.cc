#include "localizer/mapping/alignment.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "localizer/base/csv.h"
#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

const Sim3d kWorldFromModel(3.0,
                            Eigen::Quaterniond(Eigen::AngleAxisd(
                                0.7, Eigen::Vector3d(1, 2, 3).normalized())),
                            Eigen::Vector3d(10, -4, 2));

// Model-frame centres on a curve (not collinear), and their world positions
// sampled at 10 Hz as a TUM ground truth.
void MakeSurvey(std::vector<TimedCentre>* centres, Trajectory* gt) {
  for (int i = 0; i < 40; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector3d c(i * 0.5, std::sin(i * 0.2) * 2.0, 0.1 * i);
    const Eigen::Quaterniond model_from_cam(
        Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitZ()));
    if (i % 2 == 0) centres->push_back(TimedCentre{i, t, c, model_from_cam});
    StampedPose pose;
    pose.t = t;
    pose.world_from_cam =
        kWorldFromModel.TransformPose(Rigid3d(model_from_cam, c));
    gt->push_back(pose);
  }
}

TEST(AlignmentTest, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(AlignmentOptions{}.Check());
}

TEST(AlignmentTest, ParsesSpecs) {
  EXPECT_EQ(AlignSpec::Parse("survey-gt").method, AlignSpec::Method::kSurveyGt);
  EXPECT_EQ(AlignSpec::Parse("none").Name(), "none");
  const AlignSpec c = AlignSpec::Parse("control:a/b.csv");
  EXPECT_EQ(c.method, AlignSpec::Method::kControl);
  EXPECT_EQ(c.file, "a/b.csv");
  EXPECT_EQ(AlignSpec::Parse("gps:x.gpx").Name(), "gps");
  EXPECT_THROW(AlignSpec::Parse("gps:"), UsageError);
  // gps alone: the dataset's survey track.
  EXPECT_EQ(AlignSpec::Parse("gps").method, AlignSpec::Method::kGps);
  EXPECT_TRUE(AlignSpec::Parse("gps").file.empty());
  EXPECT_THROW(AlignSpec::Parse("survey"), UsageError);
}

// A straight survey (the street): centres on a line with 3 cm of sway and
// 0.5 cm of reference noise leave the roll about the line to the noise; the
// orientations fix it.
TEST(AlignmentTest, SurveyGtOrientationsFixRollOfAStraightSurvey) {
  const Sim3d world_from_model(
      2.0, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(5, 1, 0));
  std::vector<TimedCentre> centres;
  Trajectory gt;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector3d c(0.7 * i, 0.03 * std::sin(1.7 * i),
                            0.03 * std::cos(2.3 * i));
    // Looking along the line, camera y down.
    const Eigen::Quaterniond model_from_cam(
        (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished());
    centres.push_back(TimedCentre{i, t, c, model_from_cam});
    StampedPose pose;
    pose.t = t;
    pose.world_from_cam = world_from_model.TransformPose(Rigid3d(
        model_from_cam,
        // 1 cm of noise in the reference positions.
        c + 0.005 * Eigen::Vector3d(std::sin(7.1 * i), std::cos(5.3 * i),
                                    std::sin(3.7 * i))));
    gt.push_back(pose);
  }
  const AlignmentResult oriented =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  ASSERT_TRUE(oriented.ok) << oriented.message;
  EXPECT_LT(RotationAngle(oriented.world_from_model.rotation,
                          world_from_model.rotation),
            0.2 * M_PI / 180.0);
  const AlignmentResult centres_only =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt", 0.0);
  ASSERT_TRUE(centres_only.ok) << centres_only.message;
  EXPECT_GT(RotationAngle(centres_only.world_from_model.rotation,
                          world_from_model.rotation),
            RotationAngle(oriented.world_from_model.rotation,
                          world_from_model.rotation));
}

TEST(AlignmentTest, PoseAtSlerps) {
  Trajectory gt(2);
  gt[0].t = 0.0;
  gt[1].t = 1.0;
  gt[1].world_from_cam.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  const auto pose = PoseAt(gt, 0.25, 2.0);
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(Eigen::AngleAxisd(pose->rotation).angle(), 0.25, 1e-9);
  gt[1].has_rotation = false;
  EXPECT_FALSE(PoseAt(gt, 0.25, 2.0).has_value());
}

TEST(AlignmentTest, PositionAtInterpolates) {
  Trajectory gt(2);
  gt[0].t = 1.0;
  gt[1].t = 1.1;
  gt[1].world_from_cam.translation = Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(PositionAt(gt, 1.025, 0.2)->x(), 0.25, 1e-12);
  EXPECT_NEAR(PositionAt(gt, 1.15, 0.2)->x(), 1.0, 1e-12);
  EXPECT_FALSE(PositionAt(gt, 2.0, 0.2).has_value());
  EXPECT_FALSE(PositionAt({}, 1.0, 0.2).has_value());
}

TEST(AlignmentTest, SurveyGtRecoversSim3) {
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  const AlignmentResult r =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.points_used, 20);
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 1e-6);
  EXPECT_LT(r.rms_m, 1e-6);
  EXPECT_TRUE(
      r.world_from_model.rotation.isApprox(kWorldFromModel.rotation, 1e-6));
}

TEST(AlignmentTest, TooFewOrCollinearIsAStatus) {
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  centres.resize(2);
  AlignmentResult r =
      AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("2 usable"), std::string::npos) << r.message;
  // Collinear centres against a position-only reference (GPS-like) leave the
  // roll free. (With orientations in the reference they would not.)
  std::vector<TimedCentre> line;
  for (int i = 0; i < 10; ++i)
    line.push_back(TimedCentre{i, 0.1 * i, Eigen::Vector3d(i, 0, 0)});
  Trajectory positions_only = gt;
  for (StampedPose& p : positions_only) p.has_rotation = false;
  r = AlignCentres(line, positions_only, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  // Frames far from any reference time are not used.
  for (TimedCentre& c : centres) c.t += 100.0;
  r = AlignCentres(centres, gt, Sim3Options{}, 0.2, "survey-gt");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.points_used, 0);
}

TEST(AlignmentTest, ControlPointsToEnu) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  const EnuFrame enu(origin);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vl_align_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string csv = "id,x,y,z,lat,lon,alt\n";
  const std::vector<Eigen::Vector3d> model = {
      {0, 0, 0}, {10, 0, 0}, {0, 8, 0}, {3, 4, 5}};
  for (std::size_t i = 0; i < model.size(); ++i) {
    const GeoPoint g = enu.ToGeo(kWorldFromModel * model[i]);
    char line[256];
    std::snprintf(line, sizeof(line), "c%zu,%.6f,%.6f,%.6f,%.10f,%.10f,%.4f\n",
                  i, model[i].x(), model[i].y(), model[i].z(), g.lat, g.lon,
                  g.alt);
    csv += line;
  }
  WriteFileAtomic(dir / "cp.csv", csv);
  const std::vector<ControlPoint> points = ReadControlPoints(dir / "cp.csv");
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[3].id, "c3");
  const AlignmentResult r = AlignControlPoints(points, origin, Sim3Options{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.rms_m, 0.01);
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 1e-3);

  WriteFileAtomic(dir / "bad.csv", "id,x,y,z,lat,lon,alt\nc0,1,2,3,91,0,0\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  WriteFileAtomic(dir / "bad.csv", "id,x,y\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  WriteFileAtomic(dir / "bad.csv", "id,x,y,z,lat,lon,alt\nc0,1,zz,3,41,0,0\n");
  EXPECT_THROW(ReadControlPoints(dir / "bad.csv"), FileError);
  std::filesystem::remove_all(dir);
}

TEST(AlignmentTest, GpsFitIsRobustToNoise) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  const EnuFrame enu(origin);
  std::vector<TimedCentre> centres;
  Trajectory gt;
  MakeSurvey(&centres, &gt);
  GpxTrack track;
  const double epoch = 1.7e9;
  for (std::size_t i = 0; i < gt.size(); i += 5) {  // 2 Hz fixes.
    Eigen::Vector3d p = gt[i].world_from_cam.translation;
    p.x() += (i % 3 == 0 ? 0.5 : -0.5);  // Metre-level GPS noise.
    if (i == 20) p.y() += 30.0;          // One outlier.
    track.points.push_back(GpxPoint{enu.ToGeo(p), epoch + gt[i].t});
  }
  const Trajectory gps = GpsTrajectory(track, origin);
  ASSERT_EQ(gps.size(), 8u);
  EXPECT_NEAR(gps[0].t, 0.0, 1e-9);
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentResult r = AlignCentres(centres, gps, sim3, 0.6, "gps");
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 0.15);
  EXPECT_GT(r.rms_m, 0.1);
}

TEST(AlignmentTest, ParsesGpsOffsets) {
  EXPECT_EQ(GpsOffsetSpec::Parse("").mode, GpsOffsetSpec::Mode::kDefault);
  EXPECT_EQ(GpsOffsetSpec::Parse("auto").mode, GpsOffsetSpec::Mode::kEstimate);
  const GpsOffsetSpec given = GpsOffsetSpec::Parse("-7.25");
  EXPECT_EQ(given.mode, GpsOffsetSpec::Mode::kGiven);
  EXPECT_DOUBLE_EQ(given.offset_s, -7.25);
  for (const char* bad : {"7s", "soon", "nan", " "}) {
    EXPECT_THROW(GpsOffsetSpec::Parse(bad), UsageError) << bad;
  }
}

// A walk that turns and changes speed, mapped at 5 Hz in the model frame;
// 1 Hz GPS fixes with Gaussian noise of noise_m per horizontal axis (twice
// that vertically, as consumer GPS), the video started `offset_s` after the
// first fix. With correlation_s > 0 the noise is a stationary first-order
// Gauss-Markov process of that time constant (consumer GPS's drift), else
// independent from fix to fix.
void MakeGpsWalk(double offset_s, double noise_m, unsigned seed,
                 std::vector<TimedCentre>* centres, GpxTrack* track,
                 const GeoPoint& origin, double correlation_s = 0.0) {
  const auto world_at = [](double t) {
    // Along x, then curving north; speed 0.2 to 2.6 m/s.
    const double s = 1.4 * t + 6.0 * std::sin(t / 5.0);
    return Eigen::Vector3d(20.0 * std::sin(s / 20.0),
                           20.0 * (1.0 - std::cos(s / 20.0)), 0.3);
  };
  const Sim3d model_from_world = kWorldFromModel.Inverse();
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.2 * i;  // 60 s of video.
    centres->push_back(TimedCentre{i, t, model_from_world * world_at(t),
                                   Eigen::Quaterniond::Identity()});
  }
  const EnuFrame enu(origin);
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  const double rho = correlation_s > 0.0 ? std::exp(-1.0 / correlation_s) : 0;
  const Eigen::Vector3d axis_scale(1.0, 1.0, 2.0);
  // Drawn x, y, z in turn (an initializer list is evaluated in order).
  const auto draw = [&] {
    const std::array<double, 3> xyz = {noise(random), noise(random),
                                       noise(random)};
    return Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  };
  Eigen::Vector3d error = draw();
  for (int k = 0; k <= 75; ++k) {
    if (k > 0) error = rho * error + std::sqrt(1.0 - rho * rho) * draw();
    const Eigen::Vector3d p =
        world_at(k - offset_s) + axis_scale.cwiseProduct(error);
    track->points.push_back(GpxPoint{enu.ToGeo(p), 1.7e9 + k});
  }
}

// A straight walk leaves the rotation about its line unfixed at every clock
// offset: the search finds none, saying why, rather than an offset whose
// fit of a short, less straight stretch happens to succeed.
TEST(AlignmentTest, GpsClockOffsetOfAStraightWalkIsRefused) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  const auto world_at = [](double t) {
    return Eigen::Vector3d(1.3 * t, 0.02 * std::sin(11.0 * t), 1.5);
  };
  std::vector<TimedCentre> centres;
  for (int i = 0; i <= 270; ++i) {
    const double t = 0.2 * i;  // 54 s of video, 70 m.
    centres.push_back(
        TimedCentre{i, t, world_at(t), Eigen::Quaterniond::Identity()});
  }
  GpxTrack track;
  const EnuFrame enu(origin);
  for (int k = 0; k <= 60; ++k) {
    Eigen::Vector3d p = world_at(k - 6.4);
    p.x() += 2.0 * std::sin(1.7 * k);  // Consumer-grade, metres.
    p.y() += 2.0 * std::cos(2.3 * k);
    track.points.push_back(GpxPoint{enu.ToGeo(p), 1.7e9 + k});
  }
  Sim3Options sim3;
  sim3.robust = true;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  std::string why;
  const std::optional<GpsOffsetEstimate> offset =
      EstimateGpsOffset(centres, track, origin, 0.0, sim3, options, &why);
  EXPECT_FALSE(offset.has_value()) << offset->offset_s;
  EXPECT_NE(why.find("collinear"), std::string::npos) << why;
  const AlignmentResult known =
      AlignCentres(centres, GpsTrajectory(track, origin, 6.4), sim3,
                   options.gps_max_time_gap_s, "gps");
  EXPECT_FALSE(known.ok);
}

// Model-to-world error: the RMS distance of the centres mapped by an
// alignment from where the true similarity puts them.
double WorldError(const AlignmentResult& a,
                  const std::vector<TimedCentre>& centres) {
  double sum = 0.0;
  for (const TimedCentre& c : centres) {
    sum += (a.world_from_model * c.centre - kWorldFromModel * c.centre)
               .squaredNorm();
  }
  return std::sqrt(sum / centres.size());
}

// The offset is found as precisely as the fixes allow: the model it aligns
// is as far from the world as the known offset's, within 1.5x, with
// decimetre and with consumer-grade (metres) noise, on five noise draws.
TEST(AlignmentTest, GpsClockOffsetIsEstimated) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  for (const double noise_m : {0.3, 3.0}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::vector<TimedCentre> centres;
      GpxTrack track;
      MakeGpsWalk(6.4, noise_m, seed, &centres, &track, origin);
      const std::optional<GpsOffsetEstimate> estimate =
          EstimateGpsOffset(centres, track, origin, 0.0, sim3, options);
      ASSERT_TRUE(estimate.has_value()) << noise_m << " m, seed " << seed;
      EXPECT_TRUE(std::isnan(estimate->rival_s)) << estimate->rival_s;
      const std::optional<double> offset = estimate->offset_s;
      const auto fit = [&](double at) {
        return AlignCentres(centres, GpsTrajectory(track, origin, at), sim3,
                            options.gps_max_time_gap_s, "gps");
      };
      const AlignmentResult known = fit(6.4), found = fit(*offset),
                            none = fit(0.0);
      ASSERT_TRUE(known.ok && found.ok && none.ok);
      std::printf(
          "noise %.1f m, seed %u: gps clock offset %.3f +- %.3f s (true 6.40); "
          "model-to-world %.3f m, %.3f m with the known offset, %.3f m with "
          "none\n",
          noise_m, seed, *offset, estimate->sigma_s, WorldError(found, centres),
          WorldError(known, centres), WorldError(none, centres));
      // A minute's fixes place the offset to about noise / (speed changes x
      // sqrt(fixes)): some hundredths of a second with decimetre noise, half
      // a second with metres, which then shifts the model no more than the
      // noise itself does.
      const double bound = noise_m < 1.0 ? 0.1 : 1.0;  // Seconds.
      EXPECT_NEAR(*offset, 6.4, bound) << noise_m << " m, seed " << seed;
      EXPECT_LT(WorldError(found, centres), 1.5 * WorldError(known, centres))
          << noise_m << " m, seed " << seed;
      EXPECT_GT(WorldError(none, centres), 2.0 * WorldError(found, centres))
          << noise_m << " m, seed " << seed;
    }
  }
}

// Consumer GPS errors drift over tens of seconds, so neighbouring fixes
// share most of theirs: the offset's standard error must say so, and cover
// the offset's true error about as often as a standard error should.
TEST(AlignmentTest, GpsClockOffsetStandardErrorCoversDriftingErrors) {
  const GeoPoint origin{41.8708, -87.6505, 181.0};
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  int covered = 0, seeds = 0;
  for (unsigned seed = 1; seed <= 20; ++seed, ++seeds) {
    std::vector<TimedCentre> centres;
    GpxTrack track;
    MakeGpsWalk(6.4, 2.0, seed, &centres, &track, origin, 20.0);
    const std::optional<GpsOffsetEstimate> estimate =
        EstimateGpsOffset(centres, track, origin, 0.0, sim3, options);
    ASSERT_TRUE(estimate.has_value()) << "seed " << seed;
    const double error = estimate->offset_s - 6.4;
    std::printf("drifting noise, seed %u: offset error %+.3f s, sigma %.3f s\n",
                seed, error, estimate->sigma_s);
    if (std::abs(error) <= 2.0 * estimate->sigma_s) ++covered;
  }
  std::printf("within 2 sigma: %d of %d\n", covered, seeds);
  EXPECT_GE(covered, 16);  // 95% expected; 16 of 20 or more at 99% odds.
}

// Centres along `world_at` every 0.5 s for duration_s, mapped in
// kWorldFromModel's model frame, each camera looking along the walk and
// pitched down by pitch_rad; fixes at 1 Hz with `altitude_error(t)` added.
struct LevelCase {
  std::vector<TimedCentre> centres;
  Trajectory gps;
};

template <typename Path, typename AltitudeError>
LevelCase MakeLevelCase(Path world_at, double duration_s, double pitch_rad,
                        AltitudeError altitude_error) {
  LevelCase c;
  const Sim3d model_from_world = kWorldFromModel.Inverse();
  for (int i = 0; 0.5 * i <= duration_s; ++i) {
    const double t = 0.5 * i;
    const Eigen::Vector3d forward =
        (world_at(t + 0.01) - world_at(t)).normalized();
    const Eigen::Vector3d right =
        forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d world_from_cam;  // Columns: camera x (right), y (down), z.
    world_from_cam.col(2) = forward;
    world_from_cam.col(0) = right;
    world_from_cam.col(1) = forward.cross(right);
    const Eigen::Matrix3d pitched =
        Eigen::AngleAxisd(-pitch_rad, right).toRotationMatrix() *
        world_from_cam;
    c.centres.push_back(
        TimedCentre{i, t, model_from_world * world_at(t),
                    model_from_world.rotation * Eigen::Quaterniond(pitched)});
  }
  for (int k = 0; k <= duration_s; ++k) {
    StampedPose fix;
    fix.t = k;
    fix.world_from_cam.translation =
        world_at(k) + Eigen::Vector3d(0.0, 0.0, altitude_error(k));
    fix.has_rotation = false;
    c.gps.push_back(fix);
  }
  return c;
}

// A 40 m straight walk whose GPS altitude drifts by 6 m (consumer GPS's
// error persists for tens of seconds): the fit tilts the model to follow
// it, which the cameras' mean up corrects, leaving their 3 degree pitch.
TEST(AlignmentTest, LevelWithCamerasCorrectsTheTiltOfAShortWalk) {
  const auto world_at = [](double t) {
    return Eigen::Vector3d(1.3 * t, 0.05 * std::sin(2.0 * t), 1.5);
  };
  const LevelCase c =
      MakeLevelCase(world_at, 30.0, 0.06, [](double t) { return 0.2 * t; });
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  const AlignmentResult raw =
      AlignCentres(c.centres, c.gps, sim3, options.gps_max_time_gap_s, "gps");
  ASSERT_TRUE(raw.ok) << raw.message;
  const AlignmentResult level =
      LevelWithCameras(raw, c.centres, c.gps, options);
  ASSERT_TRUE(level.ok);
  const auto tilt_deg = [](const AlignmentResult& r) {
    const Eigen::Vector3d up =
        (r.world_from_model.rotation * kWorldFromModel.rotation.inverse()) *
        Eigen::Vector3d::UnitZ();
    return std::acos(std::min(1.0, up.z())) * 180.0 / M_PI;
  };
  std::printf("short walk: tilt %.2f deg as fitted, %.2f deg levelled\n",
              tilt_deg(raw), tilt_deg(level));
  EXPECT_GT(tilt_deg(raw), 5.0);
  EXPECT_LT(tilt_deg(level), 4.0);
  EXPECT_GT(level.levelled_deg, 2.0);
  EXPECT_EQ(level.residuals_m.size(), raw.residuals_m.size());
  EXPECT_GT(level.rms_m, 0.0);
  AlignmentOptions off = options;
  off.camera_tilt_deg = 0.0;
  EXPECT_EQ(LevelWithCameras(raw, c.centres, c.gps, off).levelled_deg, 0.0);
}

// A walk along a straight line leaves the roll about it free: the plain
// fit refuses it as collinear, while upright cameras fix it.
TEST(AlignmentTest, UprightCamerasFixTheRollOfAStraightWalk) {
  const auto world_at = [](double t) {
    return Eigen::Vector3d(1.3 * t, 0.0, 1.5);
  };
  const LevelCase c = MakeLevelCase(
      world_at, 40.0, 0.06, [](double t) { return 2.0 * std::sin(t / 7.0); });
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  EXPECT_FALSE(
      AlignCentres(c.centres, c.gps, sim3, options.gps_max_time_gap_s, "gps")
          .ok);
  const AlignmentResult upright = LevelWithCameras(
      AlignCentresUpright(c.centres, c.gps, sim3, options.gps_max_time_gap_s,
                          "gps", options.gps_up_lever_m),
      c.centres, c.gps, options);
  ASSERT_TRUE(upright.ok) << upright.message;
  const double error_deg = upright.world_from_model.rotation.angularDistance(
                               kWorldFromModel.rotation) *
                           180.0 / M_PI;
  std::printf("straight walk: rotation %.2f deg from the truth\n", error_deg);
  EXPECT_LT(error_deg, 4.0);  // The cameras' 3.4 degree pitch, at most.
  EXPECT_NEAR(upright.world_from_model.scale, kWorldFromModel.scale,
              0.05 * kWorldFromModel.scale);
  // Cameras lying every which way fix nothing: collinear again.
  LevelCase tumbling = c;
  for (std::size_t i = 0; i < tumbling.centres.size(); ++i) {
    tumbling.centres[i].model_from_cam = Eigen::Quaterniond(
        Eigen::AngleAxisd(2.1 * i, Eigen::Vector3d::UnitX()));
  }
  EXPECT_FALSE(AlignCentresUpright(tumbling.centres, tumbling.gps, sim3,
                                   options.gps_max_time_gap_s, "gps", 1.0)
                   .ok);
}

// A long loop's fixes fix the vertical far better than the cameras' 6
// degree pitch does: levelling hardly moves it.
TEST(AlignmentTest, LevelWithCamerasKeepsTheVerticalOfALongLoop) {
  const auto world_at = [](double t) {
    const double a = t / 100.0;
    return Eigen::Vector3d(150.0 * std::sin(a), 150.0 * (1.0 - std::cos(a)),
                           1.5);
  };
  const LevelCase c = MakeLevelCase(
      world_at, 600.0, 0.1, [](double t) { return 3.0 * std::sin(t / 37.0); });
  Sim3Options sim3;
  sim3.huber_m = 3.0;
  const AlignmentOptions options;
  const AlignmentResult level = LevelWithCameras(
      AlignCentres(c.centres, c.gps, sim3, options.gps_max_time_gap_s, "gps"),
      c.centres, c.gps, options);
  ASSERT_TRUE(level.ok) << level.message;
  EXPECT_LT(level.levelled_deg, 0.5);
}

TEST(AlignmentTest, ParsesDistanceSpecs) {
  const AlignSpec d = AlignSpec::Parse("distance:P3,P7,10.25");
  EXPECT_EQ(d.method, AlignSpec::Method::kDistance);
  EXPECT_EQ(d.Name(), "distance");
  EXPECT_EQ(d.landmark_a, "P3");
  EXPECT_EQ(d.landmark_b, "P7");
  EXPECT_DOUBLE_EQ(d.distance_m, 10.25);
  for (const char* bad :
       {"distance:", "distance:P3,P7", "distance:P3,P7,", "distance:,P7,10",
        "distance:P3,P7,10,4", "distance:P3,P7,ten", "distance:P3,P7,10m",
        "distance:P3,P3,10", "distance:P3,P7,0", "distance:P3,P7,-2",
        "distance:P3,P7,inf"}) {
    EXPECT_THROW(AlignSpec::Parse(bad), UsageError) << bad;
  }
  EXPECT_FALSE(OrientSpec::Parse("").gps);
  EXPECT_FALSE(OrientSpec::Parse("none").gps);
  const OrientSpec o = OrientSpec::Parse("gps:a.gpx");
  EXPECT_TRUE(o.gps);
  EXPECT_EQ(o.file, "a.gpx");
  EXPECT_THROW(OrientSpec::Parse("gps:"), UsageError);
  EXPECT_TRUE(OrientSpec::Parse("gps").gps);
  EXPECT_TRUE(OrientSpec::Parse("gps").file.empty());
  EXPECT_THROW(OrientSpec::Parse("north"), UsageError);
}

// A curving walk in the world mapped every 0.2 s in a model frame of unknown
// scale (kWorldFromModel), centres with millimetres of noise; landmarks P0
// and P1 passed about 10 m apart.
struct DistanceWorld {
  std::vector<TimedCentre> centres;
  std::vector<LandmarkPass> passes;
  double taped_m = 0.0;  // The world distance between the passes.
};

DistanceWorld MakeDistanceWorld() {
  const auto world_at = [](double t) {
    const double s = 1.4 * t + 3.0 * std::sin(t / 5.0);
    return Eigen::Vector3d(20.0 * std::sin(s / 20.0),
                           20.0 * (1.0 - std::cos(s / 20.0)), 1.6);
  };
  DistanceWorld w;
  const Sim3d model_from_world = kWorldFromModel.Inverse();
  for (int i = 0; i <= 150; ++i) {
    const double t = 0.2 * i;
    const Eigen::Vector3d noise(0.003 * std::sin(1.7 * i),
                                0.003 * std::cos(2.3 * i), 0.0);
    w.centres.push_back(TimedCentre{i, t,
                                    model_from_world * (world_at(t) + noise),
                                    Eigen::Quaterniond::Identity()});
  }
  w.passes = {{"P0", 4.13}, {"P1", 11.37}, {"P2", 20.0}};
  w.taped_m = (world_at(11.37) - world_at(4.13)).norm();
  return w;
}

TEST(AlignmentTest, DistanceRecoversTheScale) {
  const DistanceWorld w = MakeDistanceWorld();
  ASSERT_NEAR(w.taped_m, 10.0, 1.0);
  const AlignSpec spec =
      AlignSpec::Parse("distance:P0,P1," + FormatGeneral(w.taped_m, 12));
  const AlignmentResult r =
      AlignDistance(w.centres, w.passes, spec, AlignmentOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.method, "distance");
  EXPECT_EQ(r.orientation, "none");
  EXPECT_EQ(r.points_used, 2);
  // kWorldFromModel's scale is 3: within 0.5%.
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 0.005 * 3.0);
  EXPECT_NEAR(r.model_distance * 3.0, w.taped_m, 0.005 * w.taped_m);
  EXPECT_NEAR(r.taped_distance_m, w.taped_m, 1e-9);
  // The model stays local: no rotation, no translation.
  EXPECT_NEAR(r.world_from_model.rotation.angularDistance(
                  Eigen::Quaterniond::Identity()),
              0.0, 1e-12);
  EXPECT_EQ(r.world_from_model.translation, Eigen::Vector3d::Zero());
}

// Passes just before the first and after the last mapped frame: their
// positions extrapolated at the walker's velocity, not the end frames'
// (0.84 m nearer together: an 8% scale error).
TEST(AlignmentTest, DistanceExtrapolatesBeyondTheMappedFrames) {
  DistanceWorld w = MakeDistanceWorld();
  std::vector<TimedCentre> inner;
  for (const TimedCentre& c : w.centres) {
    if (c.t > 4.3 && c.t < 11.1) inner.push_back(c);
  }
  ASSERT_NEAR(inner.front().t, 4.4, 1e-9);  // P0 0.27 s before.
  ASSERT_NEAR(inner.back().t, 11.0, 1e-9);  // P1 0.37 s after.
  const AlignSpec spec =
      AlignSpec::Parse("distance:P0,P1," + FormatGeneral(w.taped_m, 12));
  const AlignmentResult r =
      AlignDistance(inner, w.passes, spec, AlignmentOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.world_from_model.scale, 3.0, 0.005 * 3.0);
  // A single mapped frame has no velocity: its centre.
  const AlignmentResult one =
      AlignDistance({inner.front()}, {{"P0", 4.13}, {"P1", 4.6}},
                    AlignSpec::Parse("distance:P0,P1,1"), AlignmentOptions{});
  EXPECT_FALSE(one.ok);
  EXPECT_NE(one.message.find("at the same place"), std::string::npos)
      << one.message;
}

TEST(AlignmentTest, DistanceFailuresAreAStatus) {
  DistanceWorld w = MakeDistanceWorld();
  const AlignmentOptions options;
  const auto fails = [&](const std::string& spec, const std::string& text) {
    const AlignmentResult r =
        AlignDistance(w.centres, w.passes, AlignSpec::Parse(spec), options);
    EXPECT_FALSE(r.ok) << spec;
    EXPECT_NE(r.message.find(text), std::string::npos) << r.message;
  };
  fails("distance:P0,P9,10", "no landmark P9");
  w.passes.push_back({"late", 45.0});  // After the last mapped frame.
  fails("distance:P0,late,10", "no mapped frame within");
  w.passes.push_back({"same", 4.13});  // Where P0 is.
  fails("distance:P0,same,10", "at the same place");
  EXPECT_FALSE(
      AlignDistance({}, w.passes, AlignSpec::Parse("distance:P0,P1,1"), options)
          .ok);
}

}  // namespace
}  // namespace vl
