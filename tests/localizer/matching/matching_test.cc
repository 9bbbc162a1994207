#include "localizer/matching/matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "localizer/base/error.h"

namespace vl {
namespace {

DescriptorMatrix RandomDescriptors(int n, std::mt19937& rng) {
  std::uniform_int_distribution<int> value(0, 120);
  DescriptorMatrix d(n, kDescriptorDim);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kDescriptorDim; ++k)
      d(i, k) = static_cast<uint8_t>(value(rng));
  }
  return d;
}

// `source` plus bounded noise, clamped to bytes.
Eigen::Matrix<uint8_t, 1, kDescriptorDim> Perturb(
    const Eigen::Matrix<uint8_t, 1, kDescriptorDim>& source, int amplitude,
    std::mt19937& rng) {
  std::uniform_int_distribution<int> noise(-amplitude, amplitude);
  Eigen::Matrix<uint8_t, 1, kDescriptorDim> out;
  for (int k = 0; k < kDescriptorDim; ++k) {
    out[k] =
        static_cast<uint8_t>(std::clamp(int(source[k]) + noise(rng), 0, 255));
  }
  return out;
}

TEST(MatchingOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(MatchingOptions().Check());
  EXPECT_NO_THROW(DescriptorMatchOptions().Check());
  EXPECT_NO_THROW(WindowSchedule().Check());
  EXPECT_NO_THROW(VerifyOptions().Check());
  EXPECT_EQ(DescriptorMatchOptions().ratio, 0.7);
  // The reference work's 300 frames at 30 fps, and a walker's 14 m in them.
  EXPECT_EQ(WindowSchedule().window, 0);
  EXPECT_EQ(WindowSchedule().window_s, 10.0);
  EXPECT_EQ(WindowSchedule().window_m, 14.0);
}

TEST(MatchingOptions, RejectsBadValues) {
  WindowSchedule s;
  s.full_gap_s = 11.0;
  EXPECT_THROW(s.Check(), ConfigError);
  s = WindowSchedule();
  s.window = 300;
  s.full_gap_frames = 400;
  EXPECT_THROW(s.Check(), ConfigError);
  s = WindowSchedule();
  s.UseOnly(false, false, false);
  EXPECT_THROW(s.Check(), ConfigError);
  s = WindowSchedule();
  s.min_budget = 2000;
  EXPECT_THROW(s.Check(), ConfigError);
  DescriptorMatchOptions d;
  d.ratio = 1.5;
  EXPECT_THROW(d.Check(), ConfigError);
  VerifyOptions v;
  v.min_inliers = 3;
  EXPECT_THROW(v.Check(), ConfigError);
  v = VerifyOptions();
  v.cheirality_min_angle_deg = -1;
  EXPECT_THROW(v.Check(), ConfigError);
}

// A window of `window` video frames only (with `full` frames of full
// matches), as `--window`, without the neighbour floor: the limits alone.
WindowSchedule FramesWindow(int window, int full) {
  WindowSchedule s;
  s.window = window;
  s.full_gap_frames = full;
  s.UseOnly(true, false, false);
  s.min_full_neighbours = 0;
  s.min_neighbours = 0;
  return s;
}

// Budget for two frames `gap` video frames apart at 30 fps, travel unknown.
int BudgetAtGap(const WindowSchedule& s, int gap) {
  const std::vector<SurveyPlace> places =
      PlacesAtFrameRate({1000, 1000 + gap}, 30.0);
  return MatchBudget(s, places[0], places[1]);
}

TEST(WindowSchedule, BudgetsFallWithGap) {
  const WindowSchedule s = FramesWindow(300, 90);  // All up to 90, 100 -> 20.
  EXPECT_EQ(BudgetAtGap(s, 0), -1);
  EXPECT_EQ(BudgetAtGap(s, 90), -1);
  EXPECT_EQ(BudgetAtGap(s, -90), -1);
  EXPECT_EQ(BudgetAtGap(s, 91), 100);
  EXPECT_EQ(BudgetAtGap(s, 300), 20);
  EXPECT_EQ(BudgetAtGap(s, 301), 0);
  const int mid = BudgetAtGap(s, 195);  // Half-way through the decay.
  EXPECT_NEAR(mid, 60, 2);
  int previous = 100;
  for (int gap = 91; gap <= 300; ++gap) {
    const int b = BudgetAtGap(s, gap);
    EXPECT_LE(b, previous);
    EXPECT_GE(b, 20);
    previous = b;
  }
}

TEST(WindowSchedule, DefaultsMeanThreeHundredFramesOfAWalk) {
  const WindowSchedule s;  // 10 s (3 s full), 14 m (4.2 m full).
  // A walk at 30 fps, 1.4 m/s: the same as 300 frames with 90 in full.
  auto walk = [](int frame) {
    return SurveyPlace{frame, frame / 30.0, frame / 30.0 * 1.4};
  };
  EXPECT_EQ(MatchBudget(s, walk(0), walk(89)), -1);
  EXPECT_EQ(MatchBudget(s, walk(0), walk(150)),
            BudgetAtGap(FramesWindow(300, 90), 150));
  EXPECT_EQ(MatchBudget(s, walk(0), walk(299)), 20);
  EXPECT_EQ(MatchBudget(s, walk(0), walk(301)), 0);
  // A drive at 10 fps, 10 m/s: the metres end the window after 1.4 s.
  auto drive = [](int frame) {
    return SurveyPlace{frame, frame / 10.0, frame * 1.0};
  };
  EXPECT_EQ(MatchBudget(s, drive(0), drive(4)), -1);
  // 5 m: 0.8 of the 9.8 m from the full gap to the edge.
  EXPECT_EQ(MatchBudget(s, drive(0), drive(5)), 93);
  EXPECT_EQ(MatchBudget(s, drive(0), drive(14)), 20);
  EXPECT_EQ(MatchBudget(s, drive(0), drive(15)), 0);
  // Travel unknown: the seconds alone.
  EXPECT_EQ(MatchBudget(s, SurveyPlace{0, 0.0}, SurveyPlace{99, 9.9}),
            MatchBudget(s, walk(0), walk(297)));
  EXPECT_EQ(MatchBudget(s, SurveyPlace{0, 0.0}, SurveyPlace{101, 10.1}), 0);
  // Metres only, travel unknown: nothing to judge by, not matched.
  WindowSchedule metres = s;
  metres.UseOnly(false, false, true);
  EXPECT_EQ(MatchBudget(metres, SurveyPlace{0, 0.0}, SurveyPlace{1, 0.1}), 0);
  EXPECT_EQ(MatchBudget(metres, drive(0), drive(1)), -1);
}

TEST(WindowSchedule, NeighbourFloorMatchesFramesBeyondTheLimits) {
  WindowSchedule s;  // 14 m (4.2 m full), 2 full neighbours, 5 matched.
  EXPECT_EQ(s.min_full_neighbours, 2);
  EXPECT_EQ(s.min_neighbours, 5);
  // A fast drive: selected frames 6 m apart, 0.2 s apart.
  std::vector<SurveyPlace> places;
  for (int i = 0; i < 10; ++i) {
    SurveyPlace p{2 * i, 0.2 * i, 6.0 * i};
    p.rank = i;
    places.push_back(p);
  }
  EXPECT_EQ(MatchBudget(s, places[0], places[1]), -1);  // 6 m, beyond 4.2.
  EXPECT_EQ(MatchBudget(s, places[0], places[2]), -1);  // 12 m.
  EXPECT_EQ(MatchBudget(s, places[0], places[3]), 20);  // 18 m, beyond 14.
  EXPECT_EQ(MatchBudget(s, places[2], places[7]), 20);
  EXPECT_EQ(MatchBudget(s, places[0], places[2]), -1);
  EXPECT_EQ(MatchBudget(s, places[0], places[6]), 0);
  // Without ranks the limits alone judge.
  SurveyPlace a = places[0], b = places[1];
  a.rank = b.rank = -1;
  EXPECT_EQ(MatchBudget(s, a, b), 85);  // 6 m: 0.18 of 4.2 -> 14 m.
  // Each frame is paired with its 5 nearest on each side, nearest first.
  const std::vector<FramePair> pairs = SchedulePairs(places, s);
  EXPECT_EQ(pairs.size(), 9u + 8u + 7u + 6u + 5u);
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    EXPECT_LE(pairs[k - 1].image2 - pairs[k - 1].image1,
              pairs[k].image2 - pairs[k].image1);
  }
  // Where the limits reach further, the floor changes nothing: a walk at
  // 30 fps, every 10th frame selected.
  auto walk = [](int frame) {
    SurveyPlace p{frame, frame / 30.0, frame / 30.0 * 1.4};
    p.rank = frame / 10;
    return p;
  };
  WindowSchedule limits = s;
  limits.min_full_neighbours = limits.min_neighbours = 0;
  for (int gap : {10, 30, 50, 150, 310}) {
    EXPECT_EQ(MatchBudget(s, walk(0), walk(gap)),
              MatchBudget(limits, walk(0), walk(gap)))
        << gap;
  }
  s.min_neighbours = 1;
  EXPECT_THROW(s.Check(), ConfigError);
}

TEST(WindowSchedule, FitToWindowKeepsEveryMatchOfAShortWindow) {
  WindowSchedule s = FramesWindow(300, 90);
  s.FitToWindow();
  EXPECT_EQ(s.full_gap_frames, 90);
  s.window = 20;
  EXPECT_THROW(s.Check(), ConfigError);
  s.FitToWindow();
  EXPECT_EQ(s.full_gap_frames, 20);
  EXPECT_NO_THROW(s.Check());
  EXPECT_EQ(BudgetAtGap(s, 20), -1);
  EXPECT_EQ(BudgetAtGap(s, 21), 0);
  WindowSchedule m;
  m.window_m = 2.0;
  m.FitToWindow();
  EXPECT_EQ(m.full_gap_m, 2.0);
  EXPECT_EQ(m.full_gap_s, 3.0);
}

TEST(WindowSchedule, PairsWithinWindowNearestFirst) {
  WindowSchedule s = FramesWindow(10, 4);
  s.start_budget = 50;
  s.min_budget = 10;
  const std::vector<int> frames = {0, 2, 4, 6, 8, 10, 12, 30};
  const std::vector<SurveyPlace> places = PlacesAtFrameRate(frames, 30.0);
  const std::vector<FramePair> pairs = SchedulePairs(places, s);
  // Frames 0..12 step 2: gaps <= 10 between them; frame 30 pairs with nothing.
  int expected = 0;
  for (int i = 0; i < 7; ++i) {
    for (int j = i + 1; j < 7; ++j) expected += frames[j] - frames[i] <= 10;
  }
  ASSERT_EQ(static_cast<int>(pairs.size()), expected);
  int last_gap = 0;
  for (const FramePair& p : pairs) {
    const int gap = frames[p.image2] - frames[p.image1];
    EXPECT_LT(p.image1, p.image2);
    EXPECT_LE(gap, 10);
    EXPECT_GE(gap, last_gap);
    last_gap = gap;
    EXPECT_EQ(p.budget, BudgetAtGap(s, gap));
  }
  EXPECT_EQ(AllPairs(8).size(), 28u);
  EXPECT_THROW(SchedulePairs(PlacesAtFrameRate({3, 1}, 30.0), s), ConfigError);
}

TEST(DescriptorMatching, RatioTestKeepsDistinctRejectsAmbiguous) {
  std::mt19937 rng(7);
  DescriptorMatrix train = RandomDescriptors(600, rng);
  // Rows 0..99 get near twins at 100..199: queries near them are ambiguous.
  for (int i = 0; i < 100; ++i)
    train.row(100 + i) = Perturb(train.row(i), 2, rng);
  DescriptorMatrix query(300, kDescriptorDim);
  for (int i = 0; i < 100; ++i)
    query.row(i) = Perturb(train.row(i), 3, rng);  // Ambiguous.
  for (int i = 0; i < 100; ++i) {
    query.row(100 + i) = Perturb(train.row(300 + i), 6, rng);  // Distinct.
  }
  query.bottomRows(100) = RandomDescriptors(100, rng);  // Unrelated.

  DescriptorMatchOptions options;
  const DescriptorIndex index(train, options);
  EXPECT_EQ(index.size(), 600);
  for (const auto& matches : {MatchDescriptors(query, index, options),
                              MatchDescriptorsBruteForce(query, train, 0.7)}) {
    int ambiguous = 0, correct = 0, wrong = 0, unrelated = 0;
    std::set<int> used;
    for (const FeatureMatch& m : matches) {
      EXPECT_TRUE(used.insert(m.index2).second) << "train row matched twice";
      if (m.index1 < 100) {
        ++ambiguous;
      } else if (m.index1 < 200) {
        (m.index2 == m.index1 + 200 ? correct : wrong)++;
      } else {
        ++unrelated;
      }
    }
    EXPECT_EQ(ambiguous, 0);
    EXPECT_GE(correct, 95);
    EXPECT_EQ(wrong, 0);
    EXPECT_LE(unrelated, 5);
    for (size_t i = 1; i < matches.size(); ++i) {
      EXPECT_LE(matches[i - 1].distance, matches[i].distance);
    }
  }
}

// Approximate search with few checks makes the result depend on the trees:
// the same seed must give the same trees, hence identical matches.
TEST(DescriptorMatching, SameSeedSameMatches) {
  std::mt19937 rng(11);
  const DescriptorMatrix train = RandomDescriptors(3000, rng);
  DescriptorMatrix query(500, kDescriptorDim);
  for (int i = 0; i < 500; ++i) query.row(i) = Perturb(train.row(i), 20, rng);
  DescriptorMatchOptions options;
  options.flann_checks = 4;  // Far from exact: the trees matter.
  options.ratio = 0.9;
  auto run = [&](uint64_t seed) {
    DescriptorMatchOptions o = options;
    o.seed = seed;
    const DescriptorIndex index(train, o);
    std::vector<Eigen::Vector2i> indices;
    std::vector<Eigen::Vector2f> distances;
    index.Knn2(query, &indices, &distances);
    return indices;
  };
  const std::vector<Eigen::Vector2i> a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // Shows that the seed reaches the trees.
}

TEST(DescriptorMatching, TinyIndexes) {
  std::mt19937 rng(3);
  const DescriptorMatrix one = RandomDescriptors(1, rng);
  const DescriptorMatrix query = RandomDescriptors(5, rng);
  DescriptorMatchOptions options;
  EXPECT_TRUE(
      MatchDescriptors(query, DescriptorIndex(one, options), options).empty());
  EXPECT_TRUE(MatchDescriptors(
                  query,
                  DescriptorIndex(DescriptorMatrix(0, kDescriptorDim), options),
                  options)
                  .empty());
}

// Two views of random points; the first `n_in` matches are true, the rest
// random pixels.
struct TwoViews {
  Camera camera = Camera::Pinhole(800, 600, 700, 700, 399.5, 299.5);
  FrameFeatures f1, f2;
  std::vector<FeatureMatch> matches;
  Rigid3d cam2_from_cam1;
};

TwoViews MakeTwoViews(int n_in, int n_out, unsigned seed) {
  std::mt19937 rng(seed);
  TwoViews v;
  v.camera.model = Camera::Model::kPinhole;
  v.cam2_from_cam1 =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(
                  0.1, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
              Eigen::Vector3d(-1.0, 0.1, 0.2));
  std::uniform_real_distribution<double> u(-1, 1), depth(4, 15), px(0, 800),
      py(0, 600);
  std::normal_distribution<double> noise(0, 0.3);
  auto project = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2f(
        float(v.camera.fx * p.x() / p.z() + v.camera.cx + noise(rng)),
        float(v.camera.fy * p.y() / p.z() + v.camera.cy + noise(rng)));
  };
  while (static_cast<int>(v.f1.keypoints.size()) < n_in) {
    const double z = depth(rng);
    const Eigen::Vector3d p(u(rng) * z * 0.5, u(rng) * z * 0.4, z);
    const Eigen::Vector3d q = v.cam2_from_cam1 * p;
    if (q.z() < 1) continue;
    Keypoint a, b;
    a.xy = project(p);
    b.xy = project(q);
    v.f1.keypoints.push_back(a);
    v.f2.keypoints.push_back(b);
  }
  for (int i = 0; i < n_out; ++i) {
    Keypoint a, b;
    a.xy = Eigen::Vector2f(px(rng), py(rng));
    b.xy = Eigen::Vector2f(px(rng), py(rng));
    v.f1.keypoints.push_back(a);
    v.f2.keypoints.push_back(b);
  }
  for (int i = 0; i < n_in + n_out; ++i) v.matches.push_back({i, i, 0.0f});
  return v;
}

TEST(VerifyTwoView, RejectsOutliersAndRecoversPose) {
  const TwoViews v = MakeTwoViews(200, 100, 11);
  const TwoViewGeometry g =
      VerifyTwoView(v.f1, v.f2, v.matches, v.camera, VerifyOptions());
  ASSERT_TRUE(g.verified);
  int true_inliers = 0, false_inliers = 0;
  for (const FeatureMatch& m : g.inliers)
    (m.index1 < 200 ? true_inliers : false_inliers)++;
  EXPECT_GE(true_inliers, 190);
  EXPECT_LE(false_inliers, 5);  // Random pixels rarely hit an epipolar line.
  EXPECT_LT(RotationAngle(g.cam2_from_cam1.rotation, v.cam2_from_cam1.rotation),
            0.01);
  const Eigen::Vector3d t = v.cam2_from_cam1.translation.normalized();
  EXPECT_GT(g.cam2_from_cam1.translation.normalized().dot(t), 0.99);
}

TEST(VerifyTwoView, RandomMatchesAreNotVerified) {
  const TwoViews v = MakeTwoViews(0, 200, 12);
  EXPECT_FALSE(
      VerifyTwoView(v.f1, v.f2, v.matches, v.camera, VerifyOptions()).verified);
  const TwoViews few = MakeTwoViews(10, 0, 13);
  EXPECT_FALSE(
      VerifyTwoView(few.f1, few.f2, few.matches, few.camera, VerifyOptions())
          .verified);
}

// Forward motion: wrong matches that slide along their epipolar lines to the
// far side of the epipole pass the epipolar test but triangulate behind the
// cameras; the cheirality test drops them and keeps the true matches.
TEST(VerifyTwoView, DropsEpipolarSlidesBehindTheCameras) {
  std::mt19937 rng(21);
  const Camera camera = Camera::Pinhole(800, 600, 700, 700, 399.5, 299.5);
  const Eigen::Quaterniond rotation(
      Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.1, 1, 0).normalized()));
  const Eigen::Vector3d cam2_centre(0.05, 0.02, 1.0);  // In camera 1.
  const Rigid3d cam2_from_cam1(rotation, -(rotation * cam2_centre));
  std::uniform_real_distribution<double> u(-1, 1), depth(4, 15);
  std::normal_distribution<double> noise(0, 0.3);
  auto project = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2f(
        float(camera.fx * p.x() / p.z() + camera.cx + noise(rng)),
        float(camera.fy * p.y() / p.z() + camera.cy + noise(rng)));
  };
  auto inside = [&](const Eigen::Vector2f& x) {
    return x.x() >= 0 && x.x() < camera.width && x.y() >= 0 &&
           x.y() < camera.height;
  };
  constexpr int kTrue = 200, kSlides = 40;
  FrameFeatures f1, f2;
  std::vector<FeatureMatch> matches;
  while (static_cast<int>(matches.size()) < kTrue + kSlides) {
    const bool slide = static_cast<int>(matches.size()) >= kTrue;
    const double z = depth(rng);
    const Eigen::Vector3d p(u(rng) * z * 0.5, u(rng) * z * 0.4, z);
    // A slide pairs p's pixel in view 1 with the pixel of a point on the
    // same ray behind camera 1: on p's epipolar line, past the epipole.
    const Eigen::Vector3d q = cam2_from_cam1 * (slide ? -0.3 * p : p);
    Keypoint a, b;
    a.xy = project(p);
    b.xy = project(q);
    if (!inside(a.xy) || !inside(b.xy)) continue;
    const int i = static_cast<int>(matches.size());
    f1.keypoints.push_back(a);
    f2.keypoints.push_back(b);
    matches.push_back({i, i, 0.0f});
  }
  const TwoViewGeometry g =
      VerifyTwoView(f1, f2, matches, camera, VerifyOptions());
  ASSERT_TRUE(g.verified);
  int true_inliers = 0, slides = 0;
  for (const FeatureMatch& m : g.inliers)
    (m.index1 < kTrue ? true_inliers : slides)++;
  EXPECT_GE(true_inliers, 190);
  EXPECT_LE(slides, 2);
  EXPECT_GE(g.behind_cameras, kSlides - 2);

  VerifyOptions epipolar_only;
  epipolar_only.check_cheirality = false;
  const TwoViewGeometry e =
      VerifyTwoView(f1, f2, matches, camera, epipolar_only);
  ASSERT_TRUE(e.verified);
  EXPECT_EQ(e.behind_cameras, 0);
  // Without the test the slides pass: they lie on their epipolar lines.
  EXPECT_GE(static_cast<int>(e.inliers.size()), true_inliers + kSlides - 4);
}

TEST(MatchFrames, SyntheticVideoWithSchedule) {
  // Frames along a line looking at a wall of points: each point has one
  // descriptor (with per-view noise), so true matches are known.
  std::mt19937 rng(5);
  const Camera camera = Camera::Pinhole(640, 480, 500, 500, 319.5, 239.5);
  const int n_points = 3000;
  std::uniform_real_distribution<double> x(-20, 40), y(-6, 6), z(12, 20);
  std::vector<Eigen::Vector3d> points(n_points);
  for (auto& p : points) p = Eigen::Vector3d(x(rng), y(rng), z(rng));
  const DescriptorMatrix point_descriptors = RandomDescriptors(n_points, rng);
  std::vector<int> frames;
  std::vector<FrameFeatures> features;
  std::vector<std::vector<int>> point_of_keypoint;
  for (int frame = 0; frame <= 40; frame += 4) {
    const Eigen::Vector3d centre(frame * 0.5, 0, 0);
    FrameFeatures f;
    std::vector<int> ids;
    for (int i = 0; i < n_points; ++i) {
      const Eigen::Vector3d p = points[i] - centre;
      const double u = camera.fx * p.x() / p.z() + camera.cx;
      const double v = camera.fy * p.y() / p.z() + camera.cy;
      if (u < 0 || u > 639 || v < 0 || v > 479) continue;
      Keypoint k;
      k.xy = Eigen::Vector2f(float(u), float(v));
      f.keypoints.push_back(k);
      ids.push_back(i);
    }
    f.descriptors.resize(static_cast<Eigen::Index>(ids.size()), kDescriptorDim);
    for (size_t k = 0; k < ids.size(); ++k) {
      f.descriptors.row(k) = Perturb(point_descriptors.row(ids[k]), 4, rng);
    }
    frames.push_back(frame);
    features.push_back(std::move(f));
    point_of_keypoint.push_back(ids);
  }
  MatchingOptions options;
  options.schedule = FramesWindow(24, 8);
  options.schedule.start_budget = 300;
  options.schedule.min_budget = 50;
  ThreadPool pool(2);
  const std::vector<SurveyPlace> places = PlacesAtFrameRate(frames, 30.0);
  const MatchingResult r =
      MatchFrames(places, features, camera, options, &pool);
  EXPECT_EQ(r.pairs.size(), SchedulePairs(places, options.schedule).size());
  ASSERT_FALSE(r.pairs.empty());
  int correct = 0, total = 0;
  for (const PairResult& p : r.pairs) {
    const int gap = frames[p.image2] - frames[p.image1];
    const int budget = BudgetAtGap(options.schedule, gap);
    if (budget >= 0) {
      EXPECT_LE(static_cast<int>(p.matches.size()), budget);
    }
    EXPECT_TRUE(p.geometry.verified) << "gap " << gap;
    for (const FeatureMatch& m : p.geometry.inliers) {
      correct += point_of_keypoint[p.image1][m.index1] ==
                 point_of_keypoint[p.image2][m.index2];
      ++total;
    }
  }
  EXPECT_EQ(r.pairs_verified, static_cast<int>(r.pairs.size()));
  ASSERT_GT(total, 0);
  EXPECT_GT(static_cast<double>(correct) / total, 0.99);

  options.unordered = true;
  const MatchingResult all =
      MatchFrames(places, features, camera, options, nullptr);
  EXPECT_EQ(all.pairs.size(), frames.size() * (frames.size() - 1) / 2);
}

}  // namespace
}  // namespace vl
