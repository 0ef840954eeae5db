// The process's CPU workers: one fixed set of threads shared by every stage
// that parallelises (CPU extraction, conformance of a batch, chunk
// encoding), so that no stage starts threads of its own and the whole
// process honours one thread count.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace kpe {

class ThreadPool {
 public:
  // More threads than this only cost memory (a stack each) and start-up
  // time: the pool's work is CPU-bound, and no machine kpe runs on has
  // this many cores.
  static constexpr int kMaxThreads = 1024;

  // `threads` <= 0 means every hardware thread. A parallel_for runs on up to
  // `threads` threads, the calling thread included, so the pool starts
  // threads - 1 workers (none for 1: everything runs on the caller). Throws
  // kpe::Error for more than kMaxThreads, and std::system_error saying
  // which thread when the system refuses one (the workers already started
  // are stopped first).
  explicit ThreadPool(int threads);
  // Runs the jobs still queued, then stops the workers.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls body(begin, end) over [0, count) in ranges of at most `grain`
  // indices (below 1 counts as 1), every index exactly once, and returns
  // when all are done. The caller works through ranges too and never waits
  // for a queued task to start, so a parallel_for inside a pool task cannot
  // deadlock. If ranges throw, the exception of the lowest failing range
  // reaches the caller (ranges after it may be skipped, none before it is):
  // the error does not depend on timing.
  void parallel_for(int64_t count, int64_t grain, const std::function<void(int64_t, int64_t)>& body);

  // Runs `job` on a worker (on the caller when the pool has none); the
  // future holds its completion or exception. Waiting for it from inside a
  // pool task can deadlock (the job may be queued behind the waiter), so
  // jobs are waited for by threads outside the pool.
  std::future<void> submit(std::function<void()> job);

 private:
  void stop();
  void post(std::function<void()> task);
  void work();

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace kpe
