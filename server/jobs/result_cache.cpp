#include "server/jobs/result_cache.hpp"

namespace nnm::jobs {

std::shared_ptr<const std::string> ResultCache::find(std::int64_t job) {
  std::lock_guard lock(mutex_);
  const auto found = index_.find(job);
  if (found == index_.end()) return nullptr;
  recent_.splice(recent_.begin(), recent_, found->second);
  return found->second->second;
}

void ResultCache::insert(std::int64_t job, std::shared_ptr<const std::string> result) {
  std::lock_guard lock(mutex_);
  if (!result || result->size() > capacity_bytes_ || index_.count(job)) return;
  bytes_ += result->size();
  recent_.emplace_front(job, std::move(result));
  index_[job] = recent_.begin();
  while (bytes_ > capacity_bytes_) {
    bytes_ -= recent_.back().second->size();
    index_.erase(recent_.back().first);
    recent_.pop_back();
  }
}

}  // namespace nnm::jobs
