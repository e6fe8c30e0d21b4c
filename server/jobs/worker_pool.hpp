#pragma once
// A fixed set of worker threads fed from a FIFO queue: engine work (the queue's bound is the job service's: it counts
// jobs, not tasks) and, in a pool of its own, the store reads and conversions the I/O threads must not wait for.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace nnm::jobs {

class WorkerPool {
 public:
  // workers >= 1 threads.
  explicit WorkerPool(int workers);
  // Runs what is queued, then joins.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // Queues the task; false when the pool is shutting down.
  bool submit(std::function<void()> task);
  std::size_t queued() const;
  std::size_t running() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  // Stops taking tasks, runs the queued ones, joins the threads. Idempotent.
  void shutdown();

 private:
  void work();
  // Runs the task and destroys it (and what it holds) before the pool's lock is taken again.
  static void run(std::function<void()> task);
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace nnm::jobs
