#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace vl {

// A fixed set of worker threads fed from one FIFO. One pool is created by each
// tool (sized by --threads) and handed to every stage that needs parallelism.
class ThreadPool {
 public:
  // num_threads <= 0 means one per CPU the process may run on (its affinity
  // mask, see AllowedCpuCount).
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()); }

  template <typename F>
  auto Submit(F&& task) -> std::future<std::invoke_result_t<F>> {
    using R = std::invoke_result_t<F>;
    auto packaged =
        std::make_shared<std::packaged_task<R()>>(std::forward<F>(task));
    std::future<R> result = packaged->get_future();
    Enqueue([packaged] { (*packaged)(); });
    return result;
  }

  // Runs body(i) for i in [begin, end) on the pool and waits; the calling
  // thread works too, so nested calls cannot deadlock. The first exception
  // thrown by a body is rethrown here.
  void ParallelFor(std::size_t begin, std::size_t end,
                   const std::function<void(std::size_t)>& body);

 private:
  void Enqueue(std::function<void()> task);
  void WorkerLoop();

  std::vector<std::thread> workers_;
  std::deque<std::function<void()>> tasks_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
};

// Worker count for a --threads value: <= 0 means one per CPU of the affinity
// mask (a --cores budget or `taskset`), not per CPU of the machine.
int ResolveThreadCount(int requested);

}  // namespace vl
