#include "localizer/base/thread_pool.h"

#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "localizer/base/bounded_queue.h"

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

}  // namespace
}  // namespace vl
