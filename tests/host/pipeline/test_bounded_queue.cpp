// BoundedQueue, the hand-off between pipeline stages: capacity stalls the
// producer, order is kept, close() releases both sides and lets the consumer
// drain, and many threads on each side move every item exactly once.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "host/pipeline/bounded_queue.h"

namespace kpe {
namespace {

// The kernel's state of thread `tid` of this process ('R' running, 'S'
// sleeping in a wait, ...); 0 once it has ended.
char thread_state(pid_t tid) {
  std::ifstream in("/proc/self/task/" + std::to_string(tid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return 0;
  const size_t name_end = stat.rfind(')');  // the name may hold spaces
  return name_end != std::string::npos && name_end + 2 < stat.size() ? stat[name_end + 2] : 0;
}

// `call` on a thread of its own, whose state the test can wait for instead
// of sleeping and hoping it got that far.
class WatchedThread {
 public:
  explicit WatchedThread(std::function<void()> call)
      : thread_([this, call = std::move(call)] {
          tid_ = gettid();
          call();
          returned_ = true;
        }) {}
  ~WatchedThread() {
    if (thread_.joinable()) thread_.join();
  }
  // Waits until the call either sleeps in the kernel (true: blocked, since
  // the only wait in a queue call is the queue's own, and nothing else
  // contends for its mutex) or has returned (false).
  bool blocks() const {
    for (;;) {
      if (returned_) return false;
      const pid_t tid = tid_;
      if (tid != 0 && thread_state(tid) == 'S') return !returned_;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  void join() { thread_.join(); }

 private:
  std::atomic<pid_t> tid_{0};
  std::atomic<bool> returned_{false};
  std::thread thread_;
};

TEST(BoundedQueue, AFullQueueBlocksItsProducerUntilAPop) {
  BoundedQueue<int> queue(2);
  ASSERT_TRUE(queue.push(1));
  ASSERT_TRUE(queue.push(2));
  std::atomic<bool> pushed{false};
  WatchedThread producer([&] {
    EXPECT_TRUE(queue.push(3));
    pushed = true;
  });
  EXPECT_TRUE(producer.blocks()) << "push into a full queue returned";
  EXPECT_FALSE(pushed);
  EXPECT_EQ(queue.pop(), 1);
  producer.join();
  EXPECT_TRUE(pushed);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.pop(), 3);
}

TEST(BoundedQueue, ItemsComeOutInTheOrderTheyWentIn) {
  BoundedQueue<std::unique_ptr<int>> queue(5);  // move-only items too
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(queue.push(std::make_unique<int>(i)));
  for (int i = 0; i < 5; ++i) {
    std::optional<std::unique_ptr<int>> item = queue.pop();
    ASSERT_TRUE(item.has_value());
    EXPECT_EQ(**item, i);
  }
}

TEST(BoundedQueue, CloseWakesABlockedProducer) {
  BoundedQueue<int> queue(1);
  ASSERT_TRUE(queue.push(1));
  std::atomic<int> result{-1};
  WatchedThread producer([&] { result = queue.push(2) ? 1 : 0; });
  EXPECT_TRUE(producer.blocks()) << "push into a full queue returned";
  EXPECT_EQ(result, -1);
  queue.close();
  producer.join();
  EXPECT_EQ(result, 0);  // refused: the consumer gave up
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(queue.pop(), std::nullopt);  // the refused item never arrives
}

TEST(BoundedQueue, CloseWakesABlockedConsumer) {
  BoundedQueue<int> queue(1);
  std::atomic<bool> returned{false};
  std::optional<int> item = 7;
  WatchedThread consumer([&] {
    item = queue.pop();
    returned = true;
  });
  EXPECT_TRUE(consumer.blocks()) << "pop from an empty queue returned";
  EXPECT_FALSE(returned);
  queue.close();
  consumer.join();
  EXPECT_EQ(item, std::nullopt);
}

TEST(BoundedQueue, PopDrainsWhatIsLeftAfterClose) {
  BoundedQueue<int> queue(4);
  for (int i : {10, 20, 30}) ASSERT_TRUE(queue.push(i));
  queue.close();
  EXPECT_EQ(queue.pop(), 10);
  EXPECT_EQ(queue.pop(), 20);
  EXPECT_EQ(queue.pop(), 30);
  EXPECT_EQ(queue.pop(), std::nullopt);
  EXPECT_EQ(queue.pop(), std::nullopt);
}

TEST(BoundedQueue, PushAfterCloseIsRefused) {
  BoundedQueue<int> queue(4);
  ASSERT_TRUE(queue.push(1));
  queue.close();
  EXPECT_FALSE(queue.push(2));
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(queue.pop(), std::nullopt);
}

// 4 producers and 3 consumers through a queue of 3: every item arrives
// exactly once, and each consumer sees each producer's items in order.
TEST(BoundedQueue, ManyProducersAndConsumersMoveEveryItemOnce) {
  constexpr int kProducers = 4, kConsumers = 3, kPerProducer = 20000;
  BoundedQueue<int> queue(3);
  std::vector<std::thread> producers;
  for (int p = 0; p < kProducers; ++p)
    producers.emplace_back([&queue, p] {
      for (int i = 0; i < kPerProducer; ++i) ASSERT_TRUE(queue.push(p * kPerProducer + i));
    });
  std::vector<std::vector<int>> received(kConsumers);
  std::vector<std::thread> consumers;
  for (int c = 0; c < kConsumers; ++c)
    consumers.emplace_back([&queue, &mine = received[c]] {
      while (std::optional<int> item = queue.pop()) mine.push_back(*item);
    });
  for (std::thread& t : producers) t.join();
  queue.close();
  for (std::thread& t : consumers) t.join();

  std::vector<int> all;
  for (const std::vector<int>& mine : received) {
    std::vector<int> last(kProducers, -1);
    for (int v : mine) {
      EXPECT_GT(v, last[v / kPerProducer]) << "producer " << v / kPerProducer << " out of order";
      last[v / kPerProducer] = v;
    }
    all.insert(all.end(), mine.begin(), mine.end());
  }
  std::sort(all.begin(), all.end());
  ASSERT_EQ(all.size(), static_cast<size_t>(kProducers * kPerProducer));
  for (int i = 0; i < kProducers * kPerProducer; ++i) ASSERT_EQ(all[i], i);
}

}  // namespace
}  // namespace kpe
