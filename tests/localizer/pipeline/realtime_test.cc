#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "localizer/features/sift.h"
#include "localizer/pipeline/localizer.h"
#include "localizer/pipeline/run.h"
#include "tests/localizer/pipeline/planar_scene.h"

namespace vl {
namespace {

// As in vl-localize: parallelism from vl's pool only. OpenCV's own threads
// (TBB, not instrumented) would also show up as false races under TSan.
class SerialOpenCv : public ::testing::Environment {
 public:
  void SetUp() override { SetOpenCvThreads(1); }
};
const ::testing::Environment* const kSerialOpenCv =
    ::testing::AddGlobalTestEnvironment(new SerialOpenCv);

// Real-time mode: a reader thread plays frames by the (sped-up) wall clock
// into a bounded queue, matching runs asynchronously on the pool and late
// matches are carried forward through the frame buffer. Meant for TSan too,
// so it asserts on bookkeeping and accuracy, never on speed.
TEST(RealtimePipeline, RunsThreadsAndAccountsForEveryFrame) {
  const testing::PlanarScene scene = testing::MakePlanarScene(20);
  ThreadPool pool(2);
  const LocalizerOptions options =
      LocalizerOptions::ForMode(Pacing::kRealtime, QueryKind::kVideo);
  Localizer localizer(scene.model, scene.camera, options, &pool);
  // Frame 3 and later wait until the first matching job is done, so its
  // matches must join late (on frame 3) however slow the machine is.
  testing::PlanarSource source(scene, [&](int index) {
    if (index >= 3) localizer.WaitForMatchingJobs(1);
  });
  RunOptions run_options = RunOptions::ForMode(Pacing::kRealtime);
  run_options.slowdown = 4.0;
  run_options.queue_frames = 64;  // Room for every frame, so none is dropped.
  run_options.publish = Publish::kPredicted;
  // The source waits for the localizer: it must be read live, not before.
  run_options.preload_frames = 0;
  int callbacks = 0;
  const RunSummary run =
      RunLocalizer(source, localizer, run_options, nullptr,
                   [&](const Frame&, const FrameResult&) { ++callbacks; });
  ASSERT_EQ(run.frames.size(), scene.world_from_cam.size());
  EXPECT_EQ(callbacks, static_cast<int>(run.frames.size()));
  int with_pose = 0, late_joins = 0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const FrameResult& r = run.frames[i];
    EXPECT_EQ(r.index, static_cast<int>(i));
    EXPECT_NE(r.status, "dropped");
    EXPECT_GE(r.latency_ms, 0.0);
    if (r.matched_frame >= 0 && r.matched_frame < r.index) ++late_joins;
    if (!r.filtered_world_from_cam) {
      EXPECT_FALSE(std::isfinite(r.published_t));
      continue;
    }
    ++with_pose;
    EXPECT_TRUE(r.filtered_world_from_cam->translation.allFinite());
    // Published on the device clock after the frame arrived, predicted to
    // then: the frame's pose moved on by at most what the camera's speed
    // (0.8 m/s, twice that allowed for the filter's velocity) covers in the
    // delay, however long a loaded machine makes the delay.
    EXPECT_GE(r.published_t, r.t);
    ASSERT_TRUE(r.published_world_from_cam);
    EXPECT_LT((r.published_world_from_cam->translation -
               r.filtered_world_from_cam->translation)
                  .norm(),
              0.1 + 1.6 * (r.published_t - r.t));
    if (r.raw_world_from_cam) {
      EXPECT_LT((r.raw_world_from_cam->translation -
                 scene.world_from_cam[i].translation)
                    .norm(),
                0.05);
    }
  }
  // The first frame's matches arrive on a later frame and are tracked forward.
  EXPECT_GE(late_joins, 1);
  EXPECT_GE(localizer.matching_jobs_completed(), 1);
  EXPECT_GE(run.late_matches.count, late_joins);
  EXPECT_EQ(run.late_matches.discarded, 0);  // The buffer keeps what is needed.
  const nlohmann::json timing = nlohmann::json::parse(TimingJson(run));
  EXPECT_EQ(timing["slowdown"], 4.0);
  EXPECT_EQ(timing["late_matches"]["count"], run.late_matches.count);
  EXPECT_GT(timing["device_poses_per_s"].get<double>(), 0.0);
  EXPECT_EQ(timing["stages"]["read"]["count"],
            static_cast<int>(run.frames.size()));
  EXPECT_GE(with_pose, static_cast<int>(run.frames.size()) / 2);
}

TEST(RealtimePipeline, SmallQueueDropsInsteadOfBlocking) {
  const testing::PlanarScene scene = testing::MakePlanarScene(12);
  ThreadPool pool(1);
  const LocalizerOptions options =
      LocalizerOptions::ForMode(Pacing::kRealtime, QueryKind::kVideo);
  Localizer localizer(scene.model, scene.camera, options, &pool);
  testing::PlanarSource source(scene);
  RunOptions run_options = RunOptions::ForMode(Pacing::kRealtime);
  run_options.slowdown = 1000.0;  // Frames arrive far faster than processed.
  run_options.queue_frames = 1;
  const RunSummary run = RunLocalizer(source, localizer, run_options, nullptr);
  ASSERT_EQ(run.frames.size(), scene.world_from_cam.size());
  int dropped = 0;
  for (const FrameResult& r : run.frames)
    dropped += r.status == "dropped" ? 1 : 0;
  EXPECT_LT(dropped, static_cast<int>(run.frames.size()));
}

}  // namespace
}  // namespace vl
