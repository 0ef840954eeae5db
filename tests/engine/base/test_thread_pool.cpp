// ThreadPool: every index exactly once, nested loops, errors reaching the
// caller (the lowest failing range's), a pool of one thread, async jobs,
// thread counts beyond the cap or beyond what the system gives.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"

namespace {

using kpe::ThreadPool;

// Visits of each index of [0, count) by one parallel_for.
std::vector<int> visits(ThreadPool& pool, int64_t count, int64_t grain) {
  std::vector<std::atomic<int>> seen(static_cast<size_t>(count));
  pool.parallel_for(count, grain, [&](int64_t begin, int64_t end) {
    EXPECT_LT(begin, end);
    EXPECT_LE(end - begin, std::max<int64_t>(grain, 1));
    for (int64_t i = begin; i < end; ++i) ++seen[i];
  });
  std::vector<int> out(seen.size());
  for (size_t i = 0; i < seen.size(); ++i) out[i] = seen[i];
  return out;
}

TEST(ThreadPool, EveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int64_t count : {0, 1, 7, 1000003})
      for (int64_t grain : {0, 1, 3, 7, 4097, 2000000}) {
        if (count > 1000 && grain < 3) continue;  // a million one-index ranges prove nothing more
        const std::vector<int> seen = visits(pool, count, grain);
        EXPECT_EQ(seen, std::vector<int>(static_cast<size_t>(count), 1))
            << threads << " threads, " << count << " items, grain " << grain;
      }
  }
}

// The CPUs the kernel has online, counted from its own list ("0-3,8-11").
int online_cpus() {
  std::ifstream in("/sys/devices/system/cpu/online");
  std::string ranges;
  if (!std::getline(in, ranges)) return 0;
  int count = 0;
  size_t at = 0;
  while (at < ranges.size()) {
    const size_t comma = std::min(ranges.find(',', at), ranges.size());
    const std::string range = ranges.substr(at, comma - at);
    const size_t dash = range.find('-');
    count += dash == std::string::npos ? 1 : std::stoi(range.substr(dash + 1)) - std::stoi(range.substr(0, dash)) + 1;
    at = comma + 1;
  }
  return count;
}

// As many threads as the machine has CPUs online, and that many really run
// at once: each of `threads` one-index ranges waits until all have started,
// so no thread can take a second before every one has taken its first.
TEST(ThreadPool, AllHardwareThreadsByDefault) {
  const int cpus = online_cpus();
  if (cpus == 0) GTEST_SKIP() << "no /sys/devices/system/cpu/online";
  ThreadPool pool(0);
  EXPECT_EQ(pool.threads(), cpus);
  std::mutex mutex;
  std::condition_variable all_started;
  std::set<std::thread::id> threads;
  pool.parallel_for(cpus, 1, [&](int64_t, int64_t) {
    std::unique_lock<std::mutex> lock(mutex);
    threads.insert(std::this_thread::get_id());
    all_started.notify_all();
    // Bounded, so that a pool with fewer threads fails instead of hanging.
    all_started.wait_for(lock, std::chrono::seconds(30), [&] { return static_cast<int>(threads.size()) == cpus; });
  });
  EXPECT_EQ(static_cast<int>(threads.size()), cpus);
}

TEST(ThreadPool, MoreThanTheCapIsRefused) {
  try {
    ThreadPool pool(ThreadPool::kMaxThreads + 1);
    ADD_FAILURE() << "no error";
  } catch (const kpe::Error& e) {
    EXPECT_EQ(std::string(e.what()), std::to_string(ThreadPool::kMaxThreads + 1) + " threads asked for; kpe runs at most " +
                                         std::to_string(ThreadPool::kMaxThreads));
  }
}

// In a child process whose address space leaves room for a few thread
// stacks only: the pool stops the workers it started and says which thread
// the system refused.
TEST(ThreadPool, ThreadsTheSystemRefusesAreAnError) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit stack{8 << 20, 8 << 20};
    setrlimit(RLIMIT_STACK, &stack);
    std::ifstream statm("/proc/self/statm");
    long pages = 0;
    statm >> pages;
    const rlim_t room = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (64 << 20);
    const rlimit address_space{room, room};
    setrlimit(RLIMIT_AS, &address_space);
    try {
      ThreadPool pool(1000);
    } catch (const std::system_error& e) {
      const std::string message = e.what();
      _exit(message.find("cannot start thread ") == 0 && message.find(" of 1000 (ask for fewer threads): ") !=
                                                             std::string::npos ? 0 : 2);
    }
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "2: another message, 3: no error";
}

TEST(ThreadPool, NestedParallelForCompletes) {
  // More outer ranges than workers, each issuing an inner loop: every worker
  // ends up waiting inside an inner loop, which must still finish.
  ThreadPool pool(3);
  std::vector<std::atomic<int>> seen(64 * 257);
  pool.parallel_for(64, 1, [&](int64_t begin, int64_t end) {
    for (int64_t outer = begin; outer < end; ++outer)
      pool.parallel_for(257, 5, [&](int64_t b, int64_t e) {
        for (int64_t inner = b; inner < e; ++inner) ++seen[outer * 257 + inner];
      });
  });
  for (size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], 1) << i;
}

TEST(ThreadPool, ExceptionReachesTheCallerAndThePoolStaysUsable) {
  ThreadPool pool(3);
  try {
    pool.parallel_for(1000, 1, [](int64_t begin, int64_t) {
      if (begin == 417) throw std::runtime_error("range 417");
    });
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "range 417");
  }
  EXPECT_EQ(visits(pool, 1001, 10), std::vector<int>(1001, 1));
}

TEST(ThreadPool, TheLowestFailingRangeIsReported) {
  // Ranges 300, 500 and 900 fail; with several threads 300 fails after 500
  // (it waits until 500 has thrown, for 10 s at most): the caller still sees
  // 300.
  for (int threads : {1, 2, 4})
    for (int repeat = 0; repeat < 5; ++repeat) {
      ThreadPool pool(threads);
      std::atomic<bool> threw_500{false};
      try {
        pool.parallel_for(1000, 1, [&](int64_t begin, int64_t) {
          if (begin == 300 && threads > 1) {
            const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (!threw_500 && std::chrono::steady_clock::now() < give_up)
              std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
          if (begin == 500) threw_500 = true;
          if (begin == 300 || begin == 500 || begin == 900) throw std::runtime_error(std::to_string(begin));
        });
        ADD_FAILURE() << "no throw";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "300") << threads << " threads";
      }
    }
}

TEST(ThreadPool, OneThreadRunsEverythingOnTheCaller) {
  ThreadPool pool(1);
  EXPECT_EQ(pool.threads(), 1);
  const std::thread::id caller = std::this_thread::get_id();
  int64_t next = 0;  // ranges in order, on the caller: no synchronisation needed
  pool.parallel_for(100, 7, [&](int64_t begin, int64_t end) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    EXPECT_EQ(begin, next);
    next = end;
  });
  EXPECT_EQ(next, 100);
  std::thread::id ran_on;
  pool.submit([&] { ran_on = std::this_thread::get_id(); }).get();
  EXPECT_EQ(ran_on, caller);
}

TEST(ThreadPool, AsyncJobsComplete) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> done(200);
    std::vector<std::future<void>> jobs;
    for (int j = 0; j < 200; ++j)
      jobs.push_back(pool.submit([&done, &pool, j] {
        // A job may itself run a parallel_for.
        pool.parallel_for(3, 1, [&](int64_t, int64_t) { ++done[j]; });
      }));
    for (std::future<void>& job : jobs) job.get();
    for (int j = 0; j < 200; ++j) EXPECT_EQ(done[j], 3) << threads << " threads, job " << j;
  }
}

TEST(ThreadPool, AsyncJobErrorReachesItsFuture) {
  ThreadPool pool(2);
  std::future<void> failing = pool.submit([] { throw std::runtime_error("job failed"); });
  EXPECT_THROW(failing.get(), std::runtime_error);
  bool ran = false;
  pool.submit([&] { ran = true; }).get();
  EXPECT_TRUE(ran);
}

TEST(ThreadPool, DestructionRunsTheQueuedJobs) {
  std::atomic<int> done{0};
  {
    ThreadPool pool(2);
    for (int j = 0; j < 50; ++j) pool.submit([&] { ++done; });
  }
  EXPECT_EQ(done, 50);
}

}  // namespace
