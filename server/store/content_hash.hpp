#pragma once
// A short content hash (FNV-1a, 64 bit, 16 hex digits) for indexes and cache keys; not for security, and equality is
// always decided by the content itself.
#include <string>
#include <string_view>

namespace nnm::store {

std::string content_hash(std::string_view bytes);

}  // namespace nnm::store
