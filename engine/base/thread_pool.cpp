#include "engine/base/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <system_error>

#include "engine/base/error.h"

namespace kpe {
namespace {

// One parallel_for: the ranges still to claim and those finished. Tasks
// that reach it after the last range was claimed find nothing to do; it is
// shared so that they may outlive the call.
class RangeLoop {
 public:
  RangeLoop(int64_t count, int64_t grain, const std::function<void(int64_t, int64_t)>& body)
      : count_(count), grain_(grain), ranges_((count + grain - 1) / grain), body_(body) {}

  int64_t ranges() const { return ranges_; }

  // Claims and runs ranges until none is left.
  void run() {
    for (int64_t r = next_++; r < ranges_; r = next_++) {
      if (r < failed_.load())
        try {
          body_(r * grain_, std::min(count_, (r + 1) * grain_));
        } catch (...) {
          std::lock_guard lock(mutex_);
          if (r < failed_.load()) failed_ = r, error_ = std::current_exception();
        }
      if (++finished_ == ranges_) {
        std::lock_guard lock(mutex_);  // the waiter tests finished_ under it
        done_.notify_all();
      }
    }
  }

  void wait_and_rethrow() {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return finished_ == ranges_; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  const int64_t count_, grain_, ranges_;
  const std::function<void(int64_t, int64_t)>& body_;  // called only while the caller waits
  std::atomic<int64_t> next_{0}, finished_{0};
  std::atomic<int64_t> failed_{std::numeric_limits<int64_t>::max()};
  std::mutex mutex_;
  std::condition_variable done_;
  std::exception_ptr error_;
};

}  // namespace

ThreadPool::ThreadPool(int threads) {
  if (threads > kMaxThreads)
    throw Error(std::to_string(threads) + " threads asked for; kpe runs at most " +
                std::to_string(kMaxThreads));
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int total = threads > 0 ? threads : std::min(hardware, kMaxThreads);
  try {
    workers_.reserve(total - 1);
    for (int t = 1; t < total; ++t) workers_.emplace_back([this] { work(); });
  } catch (const std::system_error& e) {
    const int started = static_cast<int>(workers_.size());
    stop();
    throw std::system_error(e.code(), "cannot start thread " + std::to_string(started + 2) + " of " +
                                          std::to_string(total) + " (ask for fewer threads)");
  }
}

ThreadPool::~ThreadPool() { stop(); }

void ThreadPool::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  ready_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
}

void ThreadPool::post(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(task));
  }
  ready_.notify_one();
}

void ThreadPool::work() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();
  }
}

void ThreadPool::parallel_for(int64_t count, int64_t grain,
                              const std::function<void(int64_t, int64_t)>& body) {
  if (count <= 0) return;
  auto loop = std::make_shared<RangeLoop>(count, std::max<int64_t>(grain, 1), body);
  const int64_t helpers = std::min<int64_t>(static_cast<int64_t>(workers_.size()), loop->ranges() - 1);
  for (int64_t h = 0; h < helpers; ++h) post([loop] { loop->run(); });
  loop->run();
  loop->wait_and_rethrow();
}

std::future<void> ThreadPool::submit(std::function<void()> job) {
  auto task = std::make_shared<std::packaged_task<void()>>(std::move(job));
  std::future<void> done = task->get_future();
  if (workers_.empty())
    (*task)();
  else
    post([task] { (*task)(); });
  return done;
}

}  // namespace kpe
