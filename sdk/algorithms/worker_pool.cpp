#include "pois/worker_pool.hpp"

#include <atomic>
#include <stdexcept>
#include <string>
#include <system_error>

namespace pois {

WorkerPool::WorkerPool(std::size_t workers)
    : WorkerPool(workers, [](std::function<void()> body) { return std::thread(std::move(body)); }) {}

WorkerPool::WorkerPool(std::size_t workers, const ThreadStarter& start_thread) {
  if (workers == 0) throw std::invalid_argument("worker pool: at least one worker is needed");
  errors_.resize(workers);
  threads_.reserve(workers - 1);
  for (std::size_t i = 1; i < workers; ++i) {
    try {
      threads_.push_back(start_thread([this, i] { thread_loop(i); }));
    } catch (const std::system_error& e) {
      // The destructor will not run: stop the started threads here, before the members
      // they wait on are destroyed.
      stop_and_join();
      throw std::system_error(e.code(), "worker pool of " + std::to_string(workers) +
                                            " workers: cannot start thread " + std::to_string(i) + " (the " +
                                            std::to_string(i - 1) +
                                            " started were stopped again); use fewer threads");
    } catch (...) {
      stop_and_join();
      throw;
    }
  }
}

WorkerPool::~WorkerPool() {
  stop_and_join();
}

void WorkerPool::stop_and_join() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void WorkerPool::thread_loop(std::size_t worker) {
  unsigned long long seen = 0;
  while (true) {
    const FunctionRef<void(std::size_t)>* job = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      job = job_;
    }
    try {
      (*job)(worker);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    bool last = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last = --running_ == 0;
    }
    if (last) done_cv_.notify_all();
  }
}

void WorkerPool::run(FunctionRef<void(std::size_t worker)> job) {
  for (auto& e : errors_) e = nullptr;
  if (!threads_.empty()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      running_ = threads_.size();
      ++generation_;
    }
    start_cv_.notify_all();
  }
  try {
    job(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  if (!threads_.empty()) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return running_ == 0; });
    job_ = nullptr;
  }
  for (auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

void WorkerPool::for_each(std::size_t count, FunctionRef<void(std::size_t item, std::size_t worker)> task) {
  if (count == 0) return;
  if (count == 1 || threads_.empty()) {
    for (std::size_t i = 0; i < count; ++i) task(i, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  run([&](std::size_t worker) {
    for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        task(i, worker);
      } catch (...) {
        next.store(count);  // the others start nothing new
        throw;
      }
    }
  });
}

}  // namespace pois
