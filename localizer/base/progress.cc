#include "localizer/base/progress.h"

namespace vl {

ProgressMeter::ProgressMeter(std::string stage, long total,
                             ProgressCallback callback,
                             std::chrono::milliseconds interval)
    : stage_(std::move(stage)),
      total_(total),
      callback_(std::move(callback)),
      interval_(interval),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {}

Progress ProgressMeter::Make(long done) const {
  Progress p;
  p.stage = stage_;
  p.done = done;
  p.total = total_;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  p.rate = elapsed > 0 ? done / elapsed : 0.0;
  p.eta_s = (p.rate > 0 && total_ > done) ? (total_ - done) / p.rate : 0.0;
  return p;
}

void ProgressMeter::Update(long done) {
  if (!callback_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ < interval_ && !(total_ > 0 && done >= total_)) return;
  last_report_ = now;
  callback_(Make(done));
}

}  // namespace vl
