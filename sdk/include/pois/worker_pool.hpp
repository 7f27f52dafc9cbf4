// A fixed set of threads shared by the sampler and the algorithms' batched work. The
// calling thread is worker 0, so a pool of one worker starts no thread at all. Work is
// split into items whose boundaries the caller fixes; which worker runs an item never
// changes its result, so callers stay deterministic for any number of workers.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>
#include "pois/component.hpp"  // POIS_API

namespace pois {

// A non-owning reference to a callable (the callable must outlive the call). Unlike
// std::function it never allocates, so hot loops can hand lambdas to the pool.
template <class Signature>
class FunctionRef;

template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F&& f)  // NOLINT: implicit, like std::function
      : object_(const_cast<void*>(static_cast<const void*>(std::addressof(f)))),
        call_([](void* o, Args... args) -> R {
          return (*static_cast<std::remove_reference_t<F>*>(o))(std::forward<Args>(args)...);
        }) {}
  R operator()(Args... args) const { return call_(object_, std::forward<Args>(args)...); }

 private:
  void* object_;
  R (*call_)(void*, Args...);
};

class POIS_API WorkerPool {
 public:
  // Starts a thread running `body`; tests substitute one that fails.
  using ThreadStarter = std::function<std::thread(std::function<void()> body)>;

  // At least one worker. If a thread cannot be started, the threads already running are
  // stopped and joined, and std::system_error says how many of how many had started.
  explicit WorkerPool(std::size_t workers);
  WorkerPool(std::size_t workers, const ThreadStarter& start_thread);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  std::size_t size() const { return threads_.size() + 1; }

  // Calls job(worker) once on every worker and returns when all have finished. If any
  // threw, the exception of the lowest-numbered worker is rethrown. Not re-entrant.
  void run(FunctionRef<void(std::size_t worker)> job);

  // Calls task(item, worker) for every item in [0, count); free workers take the next
  // item. After a throw no new items are started; the first exception is rethrown.
  void for_each(std::size_t count, FunctionRef<void(std::size_t item, std::size_t worker)> task);

 private:
  void thread_loop(std::size_t worker);
  void stop_and_join();

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const FunctionRef<void(std::size_t)>* job_ = nullptr;
  std::vector<std::exception_ptr> errors_;
  unsigned long long generation_ = 0;
  std::size_t running_ = 0;
  bool stopping_ = false;
};

}  // namespace pois
