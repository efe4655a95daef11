// ThreadPool: workers sleep on a condition variable between runs and take
// jobs from one atomic counter while a run lasts.
#include "core/thread_pool.hpp"

#include <chrono>

namespace tessera::detail {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Spins until done() or about 50 microseconds have passed; true if done().
template <class F>
bool spin_until(F&& done) {
  constexpr auto kSpin = std::chrono::microseconds(50);
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t i = 1;; ++i) {
    if (done()) return true;
    cpu_relax();
    if (i % 64 == 0 && std::chrono::steady_clock::now() - start > kSpin) return done();
  }
}

}  // namespace

ThreadPool::ThreadPool(uint32_t threads) {
  for (uint32_t i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_main(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::work(uint32_t worker) {
  for (;;) {
    uint32_t job = next_job_.fetch_add(1, std::memory_order_relaxed);
    if (job >= job_count_) return;
    (*fn_)(job, worker);
  }
}

void ThreadPool::run(uint32_t job_count,
                     const std::function<void(uint32_t job, uint32_t worker)>& fn) {
  if (job_count == 0) return;
  if (workers_.empty() || job_count == 1) {
    for (uint32_t j = 0; j < job_count; ++j) fn(j, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    job_count_ = job_count;
    next_job_.store(0, std::memory_order_relaxed);
    busy_workers_.store(uint32_t(workers_.size()));
    generation_.fetch_add(1);  // publishes fn_ and job_count_ to spinning workers
  }
  wake_.notify_all();
  work(0);
  if (!spin_until([this] { return busy_workers_.load() == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return busy_workers_.load() == 0; });
  }
  fn_ = nullptr;
}

void ThreadPool::worker_main(uint32_t worker) {
  uint64_t seen = 0;
  for (;;) {
    auto ready = [&] { return stop_.load() || generation_.load() != seen; };
    if (!spin_until(ready)) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, ready);
    }
    if (stop_.load()) return;
    seen = generation_.load();
    work(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (busy_workers_.fetch_sub(1) == 1) done_.notify_one();
    }
  }
}

}  // namespace tessera::detail
