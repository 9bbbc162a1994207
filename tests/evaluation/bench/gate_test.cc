#include "evaluation/bench/gate.h"

#include <sstream>

#include <gtest/gtest.h>

#include "evaluation/results/metric_table.h"
#include "evaluation/results/result_json.h"
#include "localizer/base/error.h"

namespace vl {
namespace {

using nlohmann::json;

Scenario WithExpectation(const std::string& expect) {
  return ParseScenario(
      "name: x\ndatasets:\n  - name: street\n    manifest: a.yaml\n"
      "expect:\n" +
          expect,
      "/tmp/x.yaml");
}

// Results as results.json holds them, through its reader.
ScenarioResult Typed(const json& results) {
  return ParseScenarioResult(results.dump(), "results.json");
}

json Results() {
  return json::parse(R"({"runs": [
    {"id": "a", "dataset": "street", "query": "same-day", "status": "ok",
     "position_error_m": {"median": 0.1, "p95": 0.3}, "coverage": 0.9,
     "within_m": {"0.5": 0.85},
     "raw": {"position_error_m": {"median": 0.08, "p95": 0.2}}},
    {"id": "b", "dataset": "street", "query": "marks", "status": "ok",
     "position_error_m": {"median": 0.4, "p95": 0.9}, "coverage": 0.7}]})");
}

TEST(GateTest, MetExpectationsPass) {
  EXPECT_TRUE(CheckExpectations(
                  WithExpectation("  - {dataset: street, query: same-day, "
                                  "median_m: 0.15, coverage: 0.9}\n"),
                  Typed(Results()))
                  .empty());
  EXPECT_TRUE(
      CheckExpectations(WithExpectation("  - {dataset: street, p95_m: 1.0}\n"),
                        Typed(Results()))
          .empty());
}

TEST(GateTest, ShortfallNamesRunFigureAndAmount) {
  const auto failures = CheckExpectations(
      WithExpectation("  - {dataset: street, median_m: 0.2, coverage: 0.8}\n"),
      Typed(Results()));
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_EQ(failures[0].run_id, "b");
  EXPECT_EQ(failures[0].figure, "median_m");
  EXPECT_EQ(failures[0].line, 6);
  const std::string text = failures[0].Describe();
  EXPECT_NE(text.find("run b"), std::string::npos) << text;
  EXPECT_NE(text.find("median_m = 0.4"), std::string::npos) << text;
  EXPECT_NE(text.find("short by 0.2"), std::string::npos) << text;
  EXPECT_EQ(failures[1].figure, "coverage");
  EXPECT_FALSE(failures[1].upper);
  EXPECT_NE(failures[1].Describe().find(">= 0.8"), std::string::npos);
}

TEST(GateTest, PeerRatiosAreGated) {
  json results = Results();
  results["runs"][0]["peer_ratio"] = {{"median", 1.1}, {"time_per_frame", 0.2}};
  const auto failures = CheckExpectations(
      WithExpectation("  - {dataset: street, query: same-day, "
                      "peer_median_ratio: 1.2, peer_time_ratio: 0.1}\n"),
      Typed(results));
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].figure, "peer_time_ratio");
  EXPECT_DOUBLE_EQ(failures[0].achieved, 0.2);
  // A run without a peer has no ratio to meet.
  const auto missing =
      CheckExpectations(WithExpectation("  - {dataset: street, query: marks, "
                                        "peer_median_ratio: 1.2}\n"),
                        Typed(results));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(missing[0].Describe().find("no figure peer_median_ratio"),
            std::string::npos)
      << missing[0].Describe();
}

TEST(GateTest, RawFiguresAreGated) {
  EXPECT_TRUE(CheckExpectations(
                  WithExpectation("  - {dataset: street, query: same-day, "
                                  "raw_median_m: 0.1, raw_p95_m: 0.25}\n"),
                  Typed(Results()))
                  .empty());
  const auto failures = CheckExpectations(
      WithExpectation(
          "  - {dataset: street, query: same-day, raw_median_m: 0.05}\n"),
      Typed(Results()));
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].Describe().find("raw_median_m = 0.08"),
            std::string::npos)
      << failures[0].Describe();
}

TEST(GateTest, MissingRunsFiguresAndFailedRunsFail) {
  EXPECT_EQ(CheckExpectations(
                WithExpectation("  - {dataset: street, query: other}\n"),
                Typed(Results()))
                .size(),
            1u);
  const auto no_figure = CheckExpectations(
      WithExpectation(
          "  - {dataset: street, query: marks, within_0_5m: 0.5}\n"),
      Typed(Results()));
  ASSERT_EQ(no_figure.size(), 1u);
  EXPECT_NE(no_figure[0].Describe().find("within_0_5m"), std::string::npos);
  json failed = Results();
  failed["runs"][0]["status"] = "failed";
  failed["runs"][0]["error"] = "vl-localize failed (exit 1)";
  const auto f = CheckExpectations(
      WithExpectation("  - {dataset: street, query: same-day}\n"),
      Typed(failed));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].Describe().find("vl-localize failed"), std::string::npos);
}

// Runs are selected by mode, slowdown and core budget; the repeats of a
// real-time setting are gated by their median, so one slow repeat does not
// fail a bound its setting meets.
TEST(GateTest, SelectorsAndTheMedianOfRepeats) {
  const auto run = [](const char* id, int cores, double slowdown, int repeat,
                      double availability) {
    return json{{"id", id},
                {"dataset", "street"},
                {"query", "same-day"},
                {"status", "ok"},
                {"settings",
                 {{"mode", "realtime"},
                  {"cores", cores},
                  {"slowdown", slowdown},
                  {"repeat", repeat}}},
                {"live", {{"availability", availability}}}};
  };
  const json results = {
      {"runs",
       {run("x10", 2, 10, 0, 0.95), run("x10_r1", 2, 10, 1, 0.5),
        run("x10_r2", 2, 10, 2, 0.93), run("c1", 1, 10, 0, 0.2),
        run("x1", 2, 1, 0, 0.99)}}};
  EXPECT_TRUE(CheckExpectations(
                  WithExpectation("  - {dataset: street, slowdown: 10, cores: "
                                  "2, mode: realtime, availability: 0.9}\n"),
                  Typed(results))
                  .empty());
  const auto failures = CheckExpectations(
      WithExpectation("  - {dataset: street, slowdown: 10, availability: "
                      "0.94}\n"),
      Typed(results));
  ASSERT_EQ(failures.size(), 2u);  // The median 0.93 and the 1-core run.
  EXPECT_EQ(failures[0].run_id, "x10 (median of 3 repeats)");
  EXPECT_DOUBLE_EQ(failures[0].achieved, 0.93);
  EXPECT_EQ(failures[1].run_id, "c1");
  const auto none = CheckExpectations(
      WithExpectation("  - {dataset: street, slowdown: 5}\n"), Typed(results));
  ASSERT_EQ(none.size(), 1u);
  EXPECT_NE(none[0].Describe().find("slowdown 5"), std::string::npos);
  EXPECT_THROW(WithExpectation("  - {dataset: street, mode: fast}\n"),
               FileError);
}

// A run with every figure of the metric table: the scored fractions of
// each default threshold and bin, raw errors and peer ratios.
RunResult RunWithEveryFigure() {
  RunResult run;
  run.id = "a";
  run.dataset = "street";
  run.status = RunStatus::kOk;
  ErrorSummary e;
  e.position_m = {10, 0.2, 0.1, 0.15, 0.3, 0.35, 0.5, 0.22};
  e.rotation_deg = {10, 1.2, 1.1, 1.3, 1.5, 1.6, 2.0, 1.25};
  e.coverage = 0.9;
  const ErrorMetricsOptions options;
  for (double t : options.position_thresholds_m) e.within.push_back({t, 0.6});
  for (const AccuracyBin& b : options.bins) e.bins.push_back({b, 0.4});
  MotionErrors m;
  m.rpe_m = {9, 0.03, 0.02, 0.03, 0.05, 0.06, 0.1, 0.035};
  m.rpe_m_per_m = 0.12;
  m.rpe_deg_per_m = 0.5;
  m.rpe_m_per_s = 0.07;
  m.rpe_deg_per_s = 0.3;
  m.jitter_m = {9, 0.011, 0.01, 0.012, 0.02, 0.025, 0.04, 0.013};
  m.jitter_deg = {9, 0.21, 0.2, 0.22, 0.3, 0.35, 0.5, 0.23};
  e.motion = m;
  run.errors = e;
  run.raw = e;
  run.peer_ratio = PeerRatio{1.1, 0.2, 1.0};
  run.live = LiveSummary{
      e.position_m, {10, 150, 120, 140, 200, 260, 400, 100, 160}, 0.9};
  TimingSummary timing;
  timing.realtime = true;
  timing.device_poses_per_s = 8.5;
  timing.latency_median_ms = 90;
  timing.late_matches = 10;
  timing.late_matches_discarded = 1;
  run.timing = timing;
  return run;
}

TEST(GateTest, BinsSetInTheScenarioAreGated) {
  const Scenario s = ParseScenario(
      "name: x\ndatasets:\n  - name: street\n    manifest: a.yaml\n"
      "thresholds_m: [0.3]\nbins: [[0.3, 3], [2, 20]]\n"
      "expect:\n  - {dataset: street, bin_0_3m_3deg: 0.8, within_0_3m: 0.5}\n",
      "/tmp/x.yaml");
  ASSERT_EQ(s.metrics.bins.size(), 2u);
  EXPECT_DOUBLE_EQ(s.metrics.bins[1].rotation_deg, 20.0);
  ScenarioResult results;
  RunResult run = RunWithEveryFigure();
  run.errors->within = {{0.3, 0.6}};
  run.errors->bins = {{{0.3, 3.0}, 0.7}, {{2.0, 20.0}, 0.9}};
  results.runs = {run};
  const auto failures = CheckExpectations(s, results);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].figure, "bin_0_3m_3deg");
  EXPECT_DOUBLE_EQ(failures[0].achieved, 0.7);
  // A bin the scenario does not score is not a key.
  EXPECT_THROW(WithExpectation("  - {dataset: street, bin_0_3m_3deg: 0.8}\n"),
               FileError);
}

// Every entry of the table is an expect: key the parser reads, and the gate
// checks it on the side of its bound: adding a figure to the table is all a
// scenario needs to bound it.
TEST(GateTest, EveryFigureOfTheMetricTableIsParsedAndGated) {
  ScenarioResult results;
  results.runs = {RunWithEveryFigure()};
  for (const MetricDefinition& m : RunMetricTable(ErrorMetricsOptions())) {
    SCOPED_TRACE(m.key);
    const double value = m.value(results.runs[0]).value();
    const bool upper = m.bound == MetricBound::kUpper;
    const auto bound = [&](double b) {
      std::ostringstream text;
      text.precision(17);
      text << "  - {dataset: street, " << m.key << ": " << b << "}\n";
      return WithExpectation(text.str());
    };
    const Scenario met = bound(value);
    ASSERT_EQ(met.expect[0].bounds.at(m.key), value);
    EXPECT_TRUE(CheckExpectations(met, results).empty());
    const auto failures =
        CheckExpectations(bound(upper ? value - 0.05 : value + 0.05), results);
    ASSERT_EQ(failures.size(), 1u);
    EXPECT_EQ(failures[0].figure, m.key);
    EXPECT_EQ(failures[0].upper, upper);
    EXPECT_DOUBLE_EQ(failures[0].achieved, value);
  }
}

// Two datasets, each with an offline run and three real-time repeats per
// query: the phone against the clean street of the same route.
json PhoneBesideStreet() {
  const auto run = [](const std::string& dataset, const std::string& query,
                      const std::string& mode, int repeat, double median,
                      double coverage) {
    const std::string id = dataset + "_" + query + "_" + mode +
                           (repeat ? "_r" + std::to_string(repeat) : "");
    return json{{"id", id},
                {"dataset", dataset},
                {"query", query},
                {"status", "ok"},
                {"settings", {{"mode", mode}, {"repeat", repeat}}},
                {"position_error_m", {{"median", median}}},
                {"coverage", coverage}};
  };
  json runs = json::array();
  for (const std::string query : {"same-day", "different-day"}) {
    const double scale = query == "same-day" ? 1.0 : 4.0;
    runs.push_back(run("street", query, "offline", 0, 0.030 * scale, 1.0));
    runs.push_back(run("phone", query, "offline", 0, 0.040 * scale, 0.99));
    for (int r = 0; r < 3; ++r) {
      runs.push_back(run("street", query, "realtime", r,
                         (0.020 + 0.002 * r) * scale, 0.98));
      runs.push_back(run("phone", query, "realtime", r, 0.033 * scale, 0.97));
    }
  }
  return {{"runs", runs}};
}

Scenario PhoneScenario(const std::string& expect) {
  return ParseScenario(
      "name: x\ndatasets:\n  - name: street\n    manifest: a.yaml\n"
      "  - name: phone\n    manifest: b.yaml\nexpect:\n" +
          expect,
      "/tmp/x.yaml");
}

// relative_to: each bound is a factor of the same setting's figure on the
// reference dataset, the median of its repeats, in the same results.
TEST(GateTest, RelativeBoundsAreFactorsOfTheReferenceRuns) {
  const ScenarioResult results = Typed(PhoneBesideStreet());
  // Offline 0.040 <= 1.5 x 0.030; real time 0.033 <= 1.5 x 0.022 (the
  // street's median repeat); coverage 0.99 >= 0.98 x 1.0, 0.97 >= 0.98 x 0.98.
  EXPECT_TRUE(CheckExpectations(
                  PhoneScenario("  - {dataset: phone, relative_to: street, "
                                "median_m: 1.5, coverage: 0.98}\n"),
                  results)
                  .empty());
  // 0.040 > 1.3 x 0.030 offline; 0.033 > 1.3 x 0.022 in real time.
  const auto failures =
      CheckExpectations(PhoneScenario("  - {dataset: phone, query: same-day, "
                                      "relative_to: street, median_m: 1.3}\n"),
                        results);
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_EQ(failures[0].run_id, "phone_same-day_offline");
  EXPECT_EQ(failures[0].reference_run, "street_same-day_offline");
  const std::string text = failures[0].Describe();
  EXPECT_NE(text.find("median_m = 0.04, expected <= 0.039 (1.3x "
                      "street_same-day_offline's 0.03; short by 0.001"),
            std::string::npos)
      << text;
  EXPECT_EQ(failures[1].run_id,
            "phone_same-day_realtime (median of 3 repeats)");
  EXPECT_EQ(failures[1].reference_run, "street_same-day_realtime");
  EXPECT_NEAR(failures[1].reference, 0.022, 1e-12);
  EXPECT_NEAR(failures[1].bound, 1.3 * 0.022, 1e-12);
}

// The reference may pin its query and mode: the phone's real-time runs
// against the street's offline same-day median, every query against one.
TEST(GateTest, RelativeBoundsMayPinTheReferencesQueryAndMode) {
  const ScenarioResult results = Typed(PhoneBesideStreet());
  const auto failures = CheckExpectations(
      PhoneScenario("  - {dataset: phone, mode: realtime, median_m: 1.5,\n"
                    "     relative_to: {dataset: street, query: same-day, "
                    "mode: offline}}\n"),
      results);
  // Same-day 0.033 <= 0.045; different-day 0.132 > 0.045.
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].run_id,
            "phone_different-day_realtime (median of 3 repeats)");
  EXPECT_EQ(failures[0].reference_run, "street_same-day_offline");
  // A query of the expectation's own dataset is a reference too.
  EXPECT_TRUE(CheckExpectations(
                  PhoneScenario("  - {dataset: phone, query: different-day, "
                                "median_m: 4.1, relative_to: {dataset: phone, "
                                "query: same-day}}\n"),
                  results)
                  .empty());
}

TEST(GateTest, MissingOrFailedReferenceRunsFail) {
  json results = PhoneBesideStreet();
  json kept = json::array();
  for (const json& run : results["runs"]) {
    if (!(run["dataset"] == "street" && run["query"] == "different-day")) {
      kept.push_back(run);
    }
  }
  results["runs"] = kept;
  const auto missing = CheckExpectations(
      PhoneScenario("  - {dataset: phone, query: different-day, mode: "
                    "offline, relative_to: street, median_m: 1.5}\n"),
      Typed(results));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(
      missing[0].Describe().find("has no reference run (street different-day"),
      std::string::npos)
      << missing[0].Describe();
  results["runs"][0]["status"] = "failed";  // street same-day offline
  results["runs"][0]["error"] = "vl-build failed (exit 1)";
  const auto failed = CheckExpectations(
      PhoneScenario("  - {dataset: phone, query: same-day, mode: offline, "
                    "relative_to: street, median_m: 1.5}\n"),
      Typed(results));
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_NE(failed[0].Describe().find(
                "reference run street_same-day_offline did not complete "
                "(vl-build failed"),
            std::string::npos)
      << failed[0].Describe();
}

TEST(GateTest, RelativeExpectationsAreChecked) {
  EXPECT_THROW(PhoneScenario("  - {dataset: phone, relative_to: cafe, "
                             "median_m: 1.5}\n"),
               FileError);
  EXPECT_THROW(PhoneScenario("  - {dataset: phone, relative_to: phone, "
                             "median_m: 1.5}\n"),
               FileError);
  EXPECT_THROW(PhoneScenario("  - {dataset: phone, relative_to: street, "
                             "median_m: 0}\n"),
               FileError);
  EXPECT_THROW(PhoneScenario("  - {dataset: phone, relative_to: {query: a}, "
                             "median_m: 1.5}\n"),
               FileError);
  EXPECT_THROW(PhoneScenario("  - {dataset: phone, relative_to: {dataset: "
                             "street, mode: fast}, median_m: 1.5}\n"),
               FileError);
  // A factor is not a fraction: coverage may be bounded at 1.02x.
  EXPECT_NO_THROW(
      PhoneScenario("  - {dataset: phone, relative_to: street, "
                    "coverage: 1.02}\n"));
}

}  // namespace
}  // namespace vl
