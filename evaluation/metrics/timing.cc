#include "evaluation/metrics/timing.h"

#include <nlohmann/json.hpp>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

template <typename T>
void Get(const nlohmann::json& object, const char* key, T* value) {
  const auto it = object.find(key);
  if (it != object.end() && !it->is_null()) *value = it->get<T>();
}

}  // namespace

TimingSummary ParseTiming(const std::string& text, const std::string& source) {
  TimingSummary summary;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object()) throw FileError(source, "timing is not a JSON object");
    Get(j, "frames", &summary.frames);
    Get(j, "frames_with_pose", &summary.frames_with_pose);
    Get(j, "poses_per_s", &summary.poses_per_s);
    if (const auto latency = j.find("latency_ms"); latency != j.end()) {
      Get(*latency, "median", &summary.latency_median_ms);
      Get(*latency, "p95", &summary.latency_p95_ms);
    }
    Get(j, "realtime", &summary.realtime);
    Get(j, "slowdown", &summary.slowdown);
    Get(j, "device_poses_per_s", &summary.device_poses_per_s);
    Get(j, "frames_dropped", &summary.frames_dropped);
    if (const auto late = j.find("late_matches"); late != j.end()) {
      Get(*late, "count", &summary.late_matches);
      Get(*late, "discarded", &summary.late_matches_discarded);
    }
    if (const auto stages = j.find("stages"); stages != j.end()) {
      for (const auto& [name, s] : stages->items()) {
        StageTiming stage;
        Get(s, "count", &stage.count);
        Get(s, "mean_ms", &stage.mean_ms);
        Get(s, "median_ms", &stage.median_ms);
        Get(s, "p95_ms", &stage.p95_ms);
        Get(s, "max_ms", &stage.max_ms);
        summary.stages[name] = stage;
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileError(source, std::string("bad timing JSON: ") + e.what());
  }
  return summary;
}

TimingSummary ReadTiming(const std::filesystem::path& path) {
  return ParseTiming(ReadFile(path), path.string());
}

}  // namespace vl
