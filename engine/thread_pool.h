// A small pool of worker threads for loops whose iterations are independent (the precision
// map's rows, the placement search's candidates). Each iteration writes only its own
// results, so the output does not depend on the number of threads (docs/design.md,
// "Determinism").
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace beams {

// the number of threads to use: `threads` when > 0, else every hardware thread.
int ResolveThreads(int threads);

class ThreadPool {
 public:
  // `threads` in all, the caller's included (0: every hardware thread).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // fn(index, worker) for every index in [0, count), worker in [0, threads()) naming the
  // thread (for per-thread scratch); returns when all are done. Not reentrant.
  void For(size_t count, const std::function<void(size_t, int)>& fn);
  int threads() const { return threads_; }

 private:
  void Work(int worker);
  void Run(int worker);

  int threads_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  // written under mutex_, read also without it while a thread polls before it sleeps.
  std::atomic<uint64_t> generation_{0};
  bool stop_ = false;
  std::atomic<int> busy_{0};
  const std::function<void(size_t, int)>* job_ = nullptr;
  size_t count_ = 0;
  std::atomic<size_t> next_{0};
};

}  // namespace beams
