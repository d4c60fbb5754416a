#include "engine/thread_pool.h"

#include <algorithm>
#include <chrono>

namespace beams {

namespace {

// how long a thread polls for the next loop (a worker) or for the others to finish (the
// caller) before it sleeps: waking a sleeping thread takes tens of microseconds here, as
// long as a pattern-search step's whole loop.
constexpr std::chrono::microseconds kPoll{200};

// returns once done() holds or kPoll has passed.
template <class Done>
void Poll(Done done) {
  const auto until = std::chrono::steady_clock::now() + kPoll;
  do {
    for (int k = 0; k < 64; ++k)
      if (done()) return;
  } while (std::chrono::steady_clock::now() < until);
}

}  // namespace

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) : threads_(ResolveThreads(threads)) {
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { Work(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::For(size_t count, const std::function<void(size_t, int)>& fn) {
  if (threads_ == 1 || count <= 1) {
    for (size_t i = 0; i < count; ++i) fn(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    count_ = count;
    next_.store(0);
    busy_ = threads_ - 1;
    ++generation_;
  }
  start_.notify_all();
  Run(0);
  Poll([&] { return busy_.load() == 0; });
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
  job_ = nullptr;
}

void ThreadPool::Work(int worker) {
  uint64_t seen = 0;
  while (true) {
    Poll([&] { return generation_.load() != seen; });
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Run(worker);
    std::lock_guard<std::mutex> lock(mutex_);
    if (--busy_ == 0) done_.notify_one();
  }
}

void ThreadPool::Run(int worker) {
  for (size_t i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) (*job_)(i, worker);
}

}  // namespace beams
