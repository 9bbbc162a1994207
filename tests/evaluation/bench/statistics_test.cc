// The statistics vl-bench writes into results.json, recomputed here from the
// trajectory, ground truth and diagnostics files each run names, without the
// metrics library: the files are parsed by hand, poses paired by time and the
// order statistics taken numpy-style. Errors vary frame to frame (unlike the
// fake tools' constant offsets), so a figure taken from the wrong sample,
// quantile or denominator shows.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evaluation/results/evaluate.h"
#include "evaluation/results/result_json.h"
#include "tests/evaluation/bench/fake_bench.h"

namespace vl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr int kGtFrames = 120;

struct Pose {
  double t = 0;
  double p[3] = {0, 0, 0};
  double q[4] = {0, 0, 0, 1};  // x y z w
};

// Ground truth frame i: walking along x, turning slowly about z.
Pose GroundTruth(int i) {
  Pose g;
  g.t = i / 10.0;
  g.p[0] = 0.5 * i;
  g.p[1] = 0.1 * std::sin(i);
  g.p[2] = 1.5;
  const double yaw = 0.01 * i;
  g.q[2] = std::sin(yaw / 2);
  g.q[3] = std::cos(yaw / 2);
  return g;
}

// An estimate of frame i off by `error_m` (direction varying with i) and
// turned a further `error_deg` about z, stamped `dt` seconds late.
Pose Estimate(int i, double error_m, double error_deg, double dt) {
  Pose e = GroundTruth(i);
  e.t += dt;
  const double a = 0.7 * i, b = 0.3 * i;
  e.p[0] += error_m * std::cos(a) * std::cos(b);
  e.p[1] += error_m * std::sin(a) * std::cos(b);
  e.p[2] += error_m * std::sin(b);
  const double yaw = 0.01 * i + error_deg * kPi / 180;
  e.q[2] = std::sin(yaw / 2);
  e.q[3] = std::cos(yaw / 2);
  return e;
}

// Spread over 0..~4.3 m with a few beyond 5 m and none on a threshold.
double FilteredError(int i) {
  return i % 23 == 0 ? 6.1 + 0.01 * i : 0.004 + 0.0713 * ((i * 37) % 61);
}
double RotationError(int i) { return 0.011 + 0.17 * ((i * 13) % 71); }

std::string Line(const Pose& p) {
  std::ostringstream out;
  out.precision(12);
  out << p.t << ' ' << p.p[0] << ' ' << p.p[1] << ' ' << p.p[2] << ' ' << p.q[0]
      << ' ' << p.q[1] << ' ' << p.q[2] << ' ' << p.q[3] << '\n';
  return out.str();
}

std::vector<Pose> ParseTum(const fs::path& file) {
  std::vector<Pose> poses;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Pose p;
    fields >> p.t >> p.p[0] >> p.p[1] >> p.p[2] >> p.q[0] >> p.q[1] >> p.q[2] >>
        p.q[3];
    poses.push_back(p);
  }
  return poses;
}

// Raw poses from the diagnostics' t and raw_* columns (rows with empty raw
// fields have no raw pose).
std::vector<Pose> ParseRaw(const fs::path& file) {
  std::vector<Pose> poses;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) {
    header.push_back(line);
  }
  std::map<std::string, int> column;
  for (int i = 0; i < static_cast<int>(header.size()); ++i) {
    column[header[i]] = i;
  }
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    cells.resize(header.size());
    if (cells[column["raw_tx"]].empty()) continue;
    Pose p;
    p.t = std::stod(cells[column["t"]]);
    const char* names[] = {"raw_tx", "raw_ty", "raw_tz", "raw_qx",
                           "raw_qy", "raw_qz", "raw_qw"};
    for (int k = 0; k < 3; ++k) p.p[k] = std::stod(cells[column[names[k]]]);
    for (int k = 0; k < 4; ++k) p.q[k] = std::stod(cells[column[names[3 + k]]]);
    poses.push_back(p);
  }
  return poses;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - lo);
}

// What results.json should say for `estimate` against `gt`.
json Expected(const std::vector<Pose>& gt, const std::vector<Pose>& estimate) {
  std::vector<double> position, rotation;
  for (const Pose& g : gt) {
    for (const Pose& e : estimate) {
      if (std::abs(e.t - g.t) > 0.02) continue;
      const double d[3] = {e.p[0] - g.p[0], e.p[1] - g.p[1], e.p[2] - g.p[2]};
      position.push_back(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      double dot = 0, n_g = 0, n_e = 0;
      for (int k = 0; k < 4; ++k) {
        dot += g.q[k] * e.q[k];
        n_g += g.q[k] * g.q[k];
        n_e += e.q[k] * e.q[k];
      }
      const double c = std::min(1.0, std::abs(dot) / std::sqrt(n_g * n_e));
      rotation.push_back(2 * std::acos(c) * 180 / kPi);
    }
  }
  const double n = static_cast<double>(gt.size());
  const auto stats = [](const std::vector<double>& v) {
    double sq = 0;
    for (double x : v) sq += x * x;
    return json{{"count", v.size()},
                {"median", Quantile(v, 0.5)},
                {"p68", Quantile(v, 0.68)},
                {"p90", Quantile(v, 0.9)},
                {"p95", Quantile(v, 0.95)},
                {"max", *std::max_element(v.begin(), v.end())},
                {"rmse", std::sqrt(sq / v.size())}};
  };
  json within = json::object();
  for (const auto& [key, threshold] :
       {std::pair{"0.25", 0.25}, {"0.5", 0.5}, {"1", 1.0}, {"5", 5.0}}) {
    within[key] = std::count_if(position.begin(), position.end(),
                                [&](double e) { return e <= threshold; }) /
                  n;
  }
  json bins = json::array();
  for (const auto& [m, deg] : {std::pair{0.25, 2.0}, {0.5, 5.0}, {5.0, 10.0}}) {
    int hits = 0;
    for (std::size_t i = 0; i < position.size(); ++i) {
      hits += position[i] <= m && rotation[i] <= deg;
    }
    bins.push_back(hits / n);
  }
  return {{"position_error_m", stats(position)},
          {"rotation_error_deg", stats(rotation)},
          {"coverage", position.size() / n},
          {"gt_frames", gt.size()},
          {"matched_frames", position.size()},
          {"within_m", within},
          {"bins", bins}};
}

void ExpectAgree(const json& actual, const json& expected) {
  for (const char* group : {"position_error_m", "rotation_error_deg"}) {
    for (const auto& [key, value] : expected[group].items()) {
      SCOPED_TRACE(std::string(group) + "." + key);
      ASSERT_TRUE(actual[group].contains(key));
      EXPECT_NEAR(actual[group][key].get<double>(), value.get<double>(), 1e-6);
    }
  }
  EXPECT_NEAR(actual["coverage"].get<double>(),
              expected["coverage"].get<double>(), 1e-12);
  EXPECT_EQ(actual["gt_frames"], expected["gt_frames"]);
  EXPECT_EQ(actual["matched_frames"], expected["matched_frames"]);
  for (const auto& [key, value] : expected["within_m"].items()) {
    SCOPED_TRACE("within_m." + key);
    EXPECT_NEAR(actual["within_m"][key].get<double>(), value.get<double>(),
                1e-12);
  }
  ASSERT_EQ(actual["bins"].size(), expected["bins"].size());
  for (std::size_t i = 0; i < expected["bins"].size(); ++i) {
    EXPECT_NEAR(actual["bins"][i]["fraction"].get<double>(),
                expected["bins"][i].get<double>(), 1e-12)
        << "bin " << i;
  }
}

TEST(StatisticsTest, ResultsAgreeWithTheFilesTheyName) {
  const fs::path dir = testing::FreshDir("statistics");
  const fs::path run_dir = dir / "run";
  fs::create_directories(run_dir);
  std::string gt_text = "# t tx ty tz qx qy qz qw\n";
  std::string estimate_text;
  std::string frames_text =
      "t,tracked,inliers,raw_tx,raw_ty,raw_tz,raw_qx,raw_qy,raw_qz,raw_qw\n";
  for (int i = 0; i < kGtFrames; ++i) {
    gt_text += Line(GroundTruth(i));
    // Every 9th frame has no filtered pose, every 7th no raw pose.
    if (i % 9 != 4) {
      estimate_text +=
          Line(Estimate(i, FilteredError(i), RotationError(i), 0.003));
    }
    std::ostringstream row;
    row.precision(12);
    row << i / 10.0 << ',' << 200 - i << ',' << 100 - i / 2;
    if (i % 7 == 3) {
      row << ",,,,,,,";
    } else {
      const Pose r = Estimate(i, 1.7 * FilteredError((i * 5) % kGtFrames),
                              0.5 * RotationError(i), 0.0);
      for (double v : r.p) row << ',' << v;
      for (double v : r.q) row << ',' << v;
    }
    frames_text += row.str() + "\n";
  }
  // A pose far from any ground-truth time pairs with nothing.
  Pose stray = GroundTruth(0);
  stray.t = 100.0;
  estimate_text += Line(stray);
  testing::WriteText(dir / "gt.txt", gt_text);
  testing::WriteText(run_dir / "trajectory.txt", estimate_text);
  testing::WriteText(run_dir / "frames.csv", frames_text);

  TrajectoryEvaluationOptions options;
  options.max_dt_s = 0.02;
  const RunEvaluation evaluation =
      EvaluateRun(dir / "gt.txt", run_dir, options);
  // Checked in results.json's form.
  const json result = ToJson(evaluation.errors);

  // Recomputed from the files the result names.
  const fs::path gt_file = evaluation.files.ground_truth;
  const fs::path trajectory = run_dir / evaluation.files.trajectory;
  const fs::path diagnostics = run_dir / evaluation.files.diagnostics;
  const std::vector<Pose> gt = ParseTum(gt_file);
  ASSERT_EQ(gt.size(), static_cast<std::size_t>(kGtFrames));
  {
    SCOPED_TRACE("filtered");
    const json expected = Expected(gt, ParseTum(trajectory));
    EXPECT_EQ(expected["matched_frames"], kGtFrames - 13);
    EXPECT_GT(expected["position_error_m"]["max"].get<double>(), 5.0);
    ExpectAgree(result, expected);
  }
  {
    SCOPED_TRACE("raw");
    ASSERT_TRUE(evaluation.raw);
    const json expected = Expected(gt, ParseRaw(diagnostics));
    EXPECT_EQ(expected["matched_frames"], kGtFrames - 17);
    ExpectAgree(ToJson(*evaluation.raw), expected);
  }
  // The per-frame errors CSV behind the report's CDFs has one row per pair.
  std::ifstream errors(run_dir / evaluation.files.errors_csv);
  int rows = -1;
  for (std::string line; std::getline(errors, line);) ++rows;
  EXPECT_EQ(rows, kGtFrames - 13);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vl
