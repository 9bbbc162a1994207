#include "localizer/base/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>

#include "localizer/base/cpu_affinity.h"

namespace vl {

int ResolveThreadCount(int requested) {
  if (requested > 0) return requested;
  return AllowedCpuCount();
}

ThreadPool::ThreadPool(int num_threads) {
  const int n = ResolveThreadCount(num_threads);
  workers_.reserve(n);
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadPool::Enqueue(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  cv_.notify_one();
}

void ThreadPool::WorkerLoop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}

void ThreadPool::ParallelFor(std::size_t begin, std::size_t end,
                             const std::function<void(std::size_t)>& body) {
  if (begin >= end) return;
  // Completion is counted per index rather than per helper task: a helper
  // still queued behind busy workers (nested calls) finds nothing left and
  // returns, so the caller never waits on it.
  struct Shared {
    std::atomic<std::size_t> next;
    std::size_t remaining;
    std::mutex mutex;
    std::condition_variable finished;
    std::exception_ptr error;
    const std::function<void(std::size_t)>* body;
  };
  auto shared = std::make_shared<Shared>();
  shared->next = begin;
  shared->remaining = end - begin;
  shared->body = &body;
  auto drain = [shared, end] {
    for (;;) {
      const std::size_t i = shared->next.fetch_add(1);
      if (i >= end) return;
      std::exception_ptr error;
      try {
        (*shared->body)(i);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(shared->mutex);
      if (error && !shared->error) shared->error = error;
      if (--shared->remaining == 0) shared->finished.notify_all();
    }
  };
  const std::size_t helpers =
      std::min<std::size_t>(workers_.size(), end - begin - 1);
  for (std::size_t i = 0; i < helpers; ++i) Enqueue(drain);
  drain();
  std::unique_lock lock(shared->mutex);
  shared->finished.wait(lock, [&] { return shared->remaining == 0; });
  if (shared->error) std::rethrow_exception(shared->error);
}

}  // namespace vl
