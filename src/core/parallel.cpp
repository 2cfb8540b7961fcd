#include "reachcast/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace reachcast {
namespace {

// Persistent helper threads: parallel_for used to start and join its threads on every call
// (tens of µs per thread, every STOMP iteration). The pool runs one job at a time; the caller is
// worker 0 and helper h is worker h + 1. Which worker runs which item is still decided by the
// atomic item counter, so results do not depend on it.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  /// Serialises the jobs; false if another job holds the pool (a concurrent or nested
  /// parallel_for), which then runs on threads of its own.
  bool try_acquire() { return busy_.try_lock(); }
  void release() { busy_.unlock(); }

  /// Runs job(w) for w in [0, helpers], w = 0 on the calling thread. Pool must be acquired.
  void run(int helpers, const std::function<void(int)>& job) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (int(threads_.size()) < helpers) {
      const int id = int(threads_.size());
      threads_.emplace_back([this, id] { loop(id); });
    }
    job_ = &job;
    helpers_ = helpers;
    remaining_ = helpers;
    ++generation_;
    lock.unlock();
    wake_.notify_all();
    job(0);
    lock.lock();
    done_.wait(lock, [&] { return remaining_ == 0; });
    job_ = nullptr;
  }

 private:
  void loop(int id) {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (id >= helpers_) continue;  // this job needs fewer helpers
      const std::function<void(int)>* job = job_;
      lock.unlock();
      (*job)(id + 1);
      lock.lock();
      if (--remaining_ == 0) done_.notify_one();
    }
  }

  std::mutex busy_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;
  int helpers_ = 0, remaining_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
};

Pool& pool() {
  static Pool instance;
  return instance;
}

}  // namespace

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

void parallel_for(int count, int threads, const std::function<void(int, int)>& body) {
  const int workers = std::min(resolve_threads(threads), std::max(count, 1));
  if (workers <= 1) {
    for (int i = 0; i < count; ++i) body(i, 0);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::function<void(int)> run = [&](int worker) {
    for (int i = next++; i < count; i = next++) {
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  Pool& p = pool();
  if (p.try_acquire()) {
    struct Release {
      Pool& pool;
      ~Release() { pool.release(); }
    } release{p};
    p.run(workers - 1, run);
  } else {
    std::vector<std::thread> own;
    for (int w = 1; w < workers; ++w) own.emplace_back(run, w);
    run(0);
    for (auto& t : own) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace reachcast
