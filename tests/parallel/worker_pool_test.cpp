#include "pois/worker_pool.hpp"

#include "child_process.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace {

TEST(WorkerPool, RefusesZeroWorkers) {
  EXPECT_THROW(pois::WorkerPool(0), std::invalid_argument);
}

TEST(WorkerPool, RunCallsEveryWorkerOnceAndTheCallerIsWorkerZero) {
  for (std::size_t n : {1u, 2u, 4u}) {
    pois::WorkerPool pool(n);
    ASSERT_EQ(pool.size(), n);
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<int> calls(n, 0);
      std::thread::id worker0;
      pool.run([&](std::size_t w) {
        ++calls[w];  // each worker writes only its own entry
        if (w == 0) worker0 = std::this_thread::get_id();
      });
      for (std::size_t w = 0; w < n; ++w) EXPECT_EQ(calls[w], 1) << "worker " << w;
      EXPECT_EQ(worker0, std::this_thread::get_id());
    }
  }
}

TEST(WorkerPool, ForEachRunsEveryItemExactlyOnce) {
  pois::WorkerPool pool(3);
  for (std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
    std::vector<std::atomic<int>> seen(count);
    std::mutex m;
    std::set<std::size_t> workers;
    pool.for_each(count, [&](std::size_t item, std::size_t worker) {
      seen[item].fetch_add(1);
      std::lock_guard<std::mutex> lock(m);
      workers.insert(worker);
    });
    for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(seen[i].load(), 1) << "item " << i;
    for (std::size_t w : workers) EXPECT_LT(w, pool.size());
  }
}

TEST(WorkerPool, AnExceptionReachesTheCallerAndThePoolStaysUsable) {
  pois::WorkerPool pool(2);
  std::atomic<int> started{0};
  EXPECT_THROW(pool.for_each(1000,
                             [&](std::size_t item, std::size_t) {
                               started.fetch_add(1);
                               if (item == 3) throw std::runtime_error("item 3");
                               // Slow items: the other worker cannot finish them all in
                               // the moment the throw takes to stop the loop.
                               std::this_thread::sleep_for(std::chrono::microseconds(200));
                             }),
               std::runtime_error);
  EXPECT_LT(started.load(), 1000);  // no new items after the throw
  // A throw on another worker than the caller is rethrown too.
  EXPECT_THROW(pool.run([](std::size_t w) {
    if (w == 1) throw std::logic_error("worker 1");
  }),
               std::logic_error);
  int sum = 0;
  std::mutex m;
  pool.for_each(10, [&](std::size_t item, std::size_t) {
    std::lock_guard<std::mutex> lock(m);
    sum += static_cast<int>(item);
  });
  EXPECT_EQ(sum, 45);
}

// Issue 16, item 4: a thread that cannot be started used to leave the started ones waiting
// on a condition variable being destroyed (a deadlock). Now they are joined and the error says so.
TEST(WorkerPool, AFailedThreadStartJoinsTheStartedThreadsAndSaysSo) {
  std::atomic<int> finished{0};
  int started = 0;
  const pois::WorkerPool::ThreadStarter fail_at_fifth = [&](std::function<void()> body) {
    if (++started == 5)
      throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
    return std::thread([body = std::move(body), &finished] {
      body();
      finished.fetch_add(1);
    });
  };
  try {
    pois::WorkerPool pool(8, fail_at_fifth);
    FAIL() << "expected the pool to fail";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::resource_unavailable_try_again);
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot start thread 5"), std::string::npos) << what;
    EXPECT_NE(what.find("the 4 started were stopped"), std::string::npos) << what;
  }
  EXPECT_EQ(finished.load(), 4) << "every started thread returns before the error reaches the caller";
}

// The same with the operating system refusing: the address space is capped so that thread
// stacks run out. Run in a child: a deadlock ends it by SIGALRM, and fails the test.
TEST(WorkerPool, RunningOutOfThreadsIsAClearErrorNotADeadlock) {
  const auto outcome = pois::testing::run_in_child(
      [] {
        std::size_t pages = 0;
        std::ifstream("/proc/self/statm") >> pages;
        const rlim_t cap =
            static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (64u << 20);
        const rlimit limit{cap, cap};
        if (::setrlimit(RLIMIT_AS, &limit) != 0) return std::string("setrlimit failed");
        try {
          pois::WorkerPool pool(1000);
        } catch (const std::system_error& e) {
          return std::string("system_error: ") + e.what();
        }
        return std::string("started 1000 threads");
      },
      30);
  EXPECT_EQ(outcome.signal, 0) << "the pool deadlocked or crashed";
  EXPECT_EQ(outcome.output.rfind("system_error: worker pool of 1000 workers: cannot start thread", 0), 0u)
      << outcome.output;
}

}  // namespace
