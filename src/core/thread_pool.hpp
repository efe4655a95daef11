// A fixed pool of worker threads for the front end and the back end. The
// calling thread works too, so a pool of N runs N jobs at once with N - 1
// threads of its own. Jobs are taken in index order from an atomic counter;
// which worker runs a job never changes what the job computes. Between runs
// and at the end of one, threads spin for a few tens of microseconds before
// they sleep: a pass runs the pool a few dozen times, and waking a sleeping
// (virtual) CPU can take longer than a run's jobs.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::detail {

class ThreadPool {
 public:
  explicit ThreadPool(uint32_t threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  uint32_t size() const { return uint32_t(workers_.size()) + 1; }

  // Runs fn(job, worker) for job in [0, job_count) and returns when all are
  // done; worker is in [0, size()), 0 being the calling thread.
  void run(uint32_t job_count, const std::function<void(uint32_t job, uint32_t worker)>& fn);

 private:
  void worker_main(uint32_t worker);
  void work(uint32_t worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(uint32_t, uint32_t)>* fn_ = nullptr;
  uint32_t job_count_ = 0;
  std::atomic<uint32_t> next_job_{0};
  std::atomic<uint32_t> busy_workers_{0};
  std::atomic<uint64_t> generation_{0};
  std::atomic<bool> stop_{false};
};

}  // namespace tessera::detail
