#include "localizer/base/thread_pool.h"

#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "localizer/base/bounded_queue.h"
#include "localizer/base/cpu_affinity.h"

namespace vl {
namespace {

TEST(ThreadPool, ParallelForVisitsEveryIndexOnce) {
  ThreadPool pool(2);
  std::vector<std::atomic<int>> hits(1000);
  pool.ParallelFor(0, hits.size(), [&](std::size_t i) { hits[i]++; });
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ThreadPool, NestedParallelForDoesNotDeadlock) {
  ThreadPool pool(2);
  std::atomic<int> total{0};
  pool.ParallelFor(0, 8, [&](std::size_t) {
    pool.ParallelFor(0, 8, [&](std::size_t) { total++; });
  });
  EXPECT_EQ(total.load(), 64);
}

TEST(ThreadPool, ParallelForRethrows) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.ParallelFor(0, 100,
                                [](std::size_t i) {
                                  if (i == 42) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
}

TEST(ThreadPool, SubmitReturnsValue) {
  ThreadPool pool(1);
  EXPECT_EQ(pool.Submit([] { return 7; }).get(), 7);
}

TEST(BoundedQueue, ProducerConsumerKeepsOrderAndCloses) {
  BoundedQueue<int> queue(4);
  std::thread producer([&] {
    for (int i = 0; i < 100; ++i) ASSERT_TRUE(queue.Push(i));
    queue.Close();
  });
  int expected = 0;
  while (auto item = queue.Pop()) EXPECT_EQ(*item, expected++);
  producer.join();
  EXPECT_EQ(expected, 100);
  EXPECT_FALSE(queue.Push(1));
}

TEST(BoundedQueue, TryPushFailsWhenFull) {
  BoundedQueue<int> queue(1);
  EXPECT_TRUE(queue.TryPush(1));
  EXPECT_FALSE(queue.TryPush(2));
  EXPECT_EQ(*queue.TryPop(), 1);
  EXPECT_FALSE(queue.TryPop().has_value());
}

TEST(BoundedQueue, PushEvictingOldestKeepsTheNewest) {
  BoundedQueue<int> queue(2);
  EXPECT_FALSE(queue.PushEvictingOldest(1).has_value());
  EXPECT_FALSE(queue.PushEvictingOldest(2).has_value());
  EXPECT_EQ(queue.PushEvictingOldest(3), 1);
  EXPECT_EQ(*queue.TryPop(), 2);
  EXPECT_EQ(*queue.TryPop(), 3);
  queue.Close();
  EXPECT_EQ(queue.PushEvictingOldest(4), 4);  // Closed: handed back.
}

// A pool sized by default follows the affinity mask (a --cores budget,
// `taskset`), not the machine's CPU count.
TEST(ThreadPool, DefaultSizeIsTheAffinityMask) {
  if (AllowedCpuCount() < 2) {
    GTEST_SKIP() << "one CPU allowed: a mask narrower than the machine "
                    "cannot be told apart";
  }
  int resolved = 0, workers = 0, allowed = 0;
  std::thread([&] {
    PinToFirstCpus(1);  // This thread only; the pool's inherit it.
    allowed = AllowedCpuCount();
    resolved = ResolveThreadCount(0);
    workers = ThreadPool(0).num_threads();
  }).join();
  EXPECT_EQ(allowed, 1);
  EXPECT_EQ(resolved, 1);
  EXPECT_EQ(workers, 1);
  EXPECT_EQ(ResolveThreadCount(0), AllowedCpuCount());
  EXPECT_EQ(ResolveThreadCount(3), 3);
}

}  // namespace
}  // namespace vl
