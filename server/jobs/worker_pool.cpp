#include "server/jobs/worker_pool.hpp"

#include <exception>
#include <iostream>

namespace nnm::jobs {

WorkerPool::WorkerPool(int workers) {
  for (int i = 0; i < (workers < 1 ? 1 : workers); ++i) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() { shutdown(); }

bool WorkerPool::submit(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    queue_.push_back(std::move(task));
  }
  wake_.notify_one();
  return true;
}

std::size_t WorkerPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t WorkerPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

void WorkerPool::shutdown() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& thread : threads_)
    if (thread.joinable()) thread.join();
}

void WorkerPool::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;
    std::function<void()> task = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    run(std::move(task));
    lock.lock();
    --running_;
  }
}

void WorkerPool::run(std::function<void()> task) {
  // The boundary of every task: an exception here is a bug, logged, and the thread goes on serving.
  try {
    task();
  } catch (const std::exception& e) {
    std::cerr << "nnm: error: a background task failed: " << e.what() << std::endl;
  } catch (...) {
    std::cerr << "nnm: error: a background task failed (not a std::exception)" << std::endl;
  }
}

}  // namespace nnm::jobs
