#pragma once
// Recently served results in memory (least recently used out first), so hot results skip the database.
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace nnm::jobs {

class ResultCache {
 public:
  explicit ResultCache(std::size_t capacity_bytes) : capacity_bytes_(capacity_bytes) {}
  std::shared_ptr<const std::string> find(std::int64_t job);
  void insert(std::int64_t job, std::shared_ptr<const std::string> result);

 private:
  using Entry = std::pair<std::int64_t, std::shared_ptr<const std::string>>;
  const std::size_t capacity_bytes_;
  std::mutex mutex_;
  std::list<Entry> recent_;  // most recent first
  std::unordered_map<std::int64_t, std::list<Entry>::iterator> index_;
  std::size_t bytes_ = 0;
};

}  // namespace nnm::jobs
