// vl's evaluator on evo's own test trajectories (../shared/datasets/evo, or
// $VL_DATA_DIR/evo), checked against an independent computation written here
// from evo's definitions: association by a full argmin scan, alignment by
// Horn's quaternion method instead of Umeyama's SVD, RPE on 4x4 matrices.
// Skipped, saying so, when the data is absent.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "evaluation/metrics/trajectory_evaluation.h"
#include "localizer/geometry/tum.h"
#include "tests/localizer/base/build_paths.h"

namespace vl {
namespace {
namespace fs = std::filesystem;

fs::path EvoDir() {
  const char* env = std::getenv("VL_DATA_DIR");
  return (env != nullptr
              ? fs::path(env)
              : vl::testing_util::SourceDir() / ".." / "shared" / "datasets") /
         "evo";
}

// evo's statistics, straight from numpy's definitions.
struct Stats {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};

Stats Reference(std::vector<double> e) {
  Stats s;
  std::sort(e.begin(), e.end());
  const double n = e.size();
  for (double v : e) {
    s.mean += v / n;
    s.rmse += v * v / n;
  }
  s.rmse = std::sqrt(s.rmse);
  for (double v : e) s.std += (v - s.mean) * (v - s.mean) / n;
  s.std = std::sqrt(s.std);
  const std::size_t h = e.size() / 2;
  s.median = e.size() % 2 ? e[h] : 0.5 * (e[h - 1] + e[h]);
  s.min = e.front();
  s.max = e.back();
  return s;
}

void ExpectStats(const SummaryStats& got, const Stats& want, double tol) {
  EXPECT_NEAR(got.rmse, want.rmse, tol);
  EXPECT_NEAR(got.mean, want.mean, tol);
  EXPECT_NEAR(got.median, want.median, tol);
  EXPECT_NEAR(got.std, want.std, tol);
  EXPECT_NEAR(got.min, want.min, tol);
  EXPECT_NEAR(got.max, want.max, tol);
}

Eigen::Matrix4d Matrix(const Rigid3d& pose) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = pose.rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = pose.translation;
  return m;
}

struct Synced {
  std::vector<Eigen::Matrix4d> gt, est;
};

// evo's associate_trajectories by brute force.
Synced Associate(const Trajectory& gt, const Trajectory& est, double max_dt) {
  const bool gt_short = est.size() > gt.size();
  const Trajectory& s = gt_short ? gt : est;
  const Trajectory& l = gt_short ? est : gt;
  Synced out;
  for (const StampedPose& p : s) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < l.size(); ++j) {
      if (std::abs(l[j].t - p.t) < std::abs(l[best].t - p.t)) best = j;
    }
    if (std::abs(l[best].t - p.t) > max_dt) continue;
    const Eigen::Matrix4d a = Matrix(p.world_from_cam);
    const Eigen::Matrix4d b = Matrix(l[best].world_from_cam);
    out.gt.push_back(gt_short ? a : b);
    out.est.push_back(gt_short ? b : a);
  }
  return out;
}

// Horn (1987): the rotation maximising sum y'.(R x') is the top eigenvector
// of a symmetric 4x4 matrix; the scale follows as sum y'.(R x') / sum |x'|^2.
Eigen::Matrix4d Horn(const Synced& s, bool with_scale) {
  const int n = s.gt.size();
  Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    mx += s.est[i].topRightCorner<3, 1>() / n;
    my += s.gt[i].topRightCorner<3, 1>() / n;
  }
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    m += (s.est[i].topRightCorner<3, 1>() - mx) *
         (s.gt[i].topRightCorner<3, 1>() - my).transpose();
  }
  Eigen::Matrix4d k;
  k << m(0, 0) + m(1, 1) + m(2, 2), m(1, 2) - m(2, 1), m(2, 0) - m(0, 2),
      m(0, 1) - m(1, 0),  //
      m(1, 2) - m(2, 1), m(0, 0) - m(1, 1) - m(2, 2), m(0, 1) + m(1, 0),
      m(2, 0) + m(0, 2),  //
      m(2, 0) - m(0, 2), m(0, 1) + m(1, 0), -m(0, 0) + m(1, 1) - m(2, 2),
      m(1, 2) + m(2, 1),  //
      m(0, 1) - m(1, 0), m(2, 0) + m(0, 2), m(1, 2) + m(2, 1),
      -m(0, 0) - m(1, 1) + m(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(k);
  const Eigen::Vector4d q = eig.eigenvectors().col(3);
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = s.est[i].topRightCorner<3, 1>() - mx;
    num += (s.gt[i].topRightCorner<3, 1>() - my).dot(r * x);
    den += x.squaredNorm();
  }
  const double c = with_scale ? num / den : 1.0;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = c * r;
  t.topRightCorner<3, 1>() = my - c * r * mx;
  return t;
}

// evo's PosePath3D.align: scale the positions, then left-multiply [R | t].
void Apply(const Eigen::Matrix4d& sim3, std::vector<Eigen::Matrix4d>* poses) {
  const double c = sim3.topLeftCorner<3, 3>().col(0).norm();
  for (Eigen::Matrix4d& p : *poses) {
    Eigen::Matrix4d rigid = sim3;
    rigid.topLeftCorner<3, 3>() /= c;
    p.topRightCorner<3, 1>() *= c;
    p = rigid * p;
  }
}

double AngleDeg(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// evo's RPE (consecutive pairs; ids from the estimate), translation part and
// angle in degrees.
void Rpe(const Synced& s, double delta, bool metres, std::vector<double>* t,
         std::vector<double>* r) {
  std::vector<int> ids;
  if (!metres) {
    for (int i = 0; i < static_cast<int>(s.est.size());
         i += static_cast<int>(delta)) {
      ids.push_back(i);
    }
  } else {
    double path = 0.0;
    for (std::size_t i = 0; i < s.est.size(); ++i) {
      if (i > 0) {
        path += (s.est[i].topRightCorner<3, 1>() -
                 s.est[i - 1].topRightCorner<3, 1>())
                    .norm();
      }
      if (path >= delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
  }
  for (std::size_t k = 1; k < ids.size(); ++k) {
    const int i = ids[k - 1], j = ids[k];
    const Eigen::Matrix4d q = s.gt[i].inverse() * s.gt[j];
    const Eigen::Matrix4d p = s.est[i].inverse() * s.est[j];
    const Eigen::Matrix4d e = q.inverse() * p;
    t->push_back(e.topRightCorner<3, 1>().norm());
    r->push_back(AngleDeg(e.topLeftCorner<3, 3>()));
  }
}

struct Case {
  const char* gt;
  const char* est;
  TrajectoryAlignment align;
  double delta;
  DeltaUnit unit;
};

class EvoData : public ::testing::TestWithParam<Case> {};

TEST_P(EvoData, MatchesAnIndependentComputation) {
  const Case c = GetParam();
  if (!fs::exists(EvoDir() / c.gt)) {
    GTEST_SKIP() << "no evo test data at " << EvoDir() << " (set VL_DATA_DIR)";
  }
  const Trajectory gt = ReadTum(EvoDir() / c.gt);
  const Trajectory est = ReadTum(EvoDir() / c.est);
  TrajectoryEvaluationOptions options;
  options.align = c.align;
  options.delta = c.delta;
  options.delta_unit = c.unit;
  const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
  ASSERT_TRUE(e.ok()) << e.message;

  Synced s = Associate(gt, est, 0.01);
  ASSERT_EQ(e.pairs.size(), s.gt.size());
  std::vector<double> rpe_t, rpe_r;
  Rpe(s, c.delta, c.unit == DeltaUnit::kMetres, &rpe_t, &rpe_r);
  ASSERT_EQ(e.rpe.errors.size(), rpe_t.size());
  ExpectStats(e.rpe.translation_m, Reference(rpe_t), 1e-9);
  ExpectStats(e.rpe.rotation_deg, Reference(rpe_r), 1e-5);
  if (c.align != TrajectoryAlignment::kNone) {
    const Eigen::Matrix4d sim3 = Horn(s, c.align == TrajectoryAlignment::kSim3);
    const double scale = sim3.topLeftCorner<3, 3>().col(0).norm();
    EXPECT_NEAR(e.gt_from_estimate.scale, scale, 1e-9);
    Apply(sim3, &s.est);
  }
  std::vector<double> ape, ape_deg;
  for (std::size_t i = 0; i < s.gt.size(); ++i) {
    ape.push_back(
        (s.est[i].topRightCorner<3, 1>() - s.gt[i].topRightCorner<3, 1>())
            .norm());
    ape_deg.push_back(
        AngleDeg((s.est[i].inverse() * s.gt[i]).topLeftCorner<3, 3>()));
  }
  ExpectStats(e.ape_m, Reference(ape), 1e-9);
  ExpectStats(e.ape_rotation_deg, Reference(ape_deg), 1e-5);
  if (c.align == TrajectoryAlignment::kSim3) {
    std::vector<double> t, r;
    Rpe(s, c.delta, c.unit == DeltaUnit::kMetres, &t, &r);
    ASSERT_TRUE(e.rpe_aligned.has_value());
    ExpectStats(e.rpe_aligned->translation_m, Reference(t), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Trajectories, EvoData,
    ::testing::Values(
        Case{"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt",
             TrajectoryAlignment::kSe3, 1, DeltaUnit::kFrames},
        Case{"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt",
             TrajectoryAlignment::kNone, 0.5, DeltaUnit::kMetres},
        Case{"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt",
             TrajectoryAlignment::kSe3, 10, DeltaUnit::kFrames},
        Case{"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt",
             TrajectoryAlignment::kNone, 0.1, DeltaUnit::kMetres},
        Case{"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-ORB_kf_mono.txt",
             TrajectoryAlignment::kSim3, 1, DeltaUnit::kFrames},
        Case{"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-ORB_kf_mono.txt",
             TrajectoryAlignment::kSim3, 0.2, DeltaUnit::kMetres}));

}  // namespace
}  // namespace vl
