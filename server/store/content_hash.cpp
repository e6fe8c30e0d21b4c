#include "server/store/content_hash.hpp"

#include <cstdint>
#include <cstdio>

namespace nnm::store {

std::string content_hash(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;  // the FNV-1a 64-bit offset basis
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(hash));
  return digits;
}

}  // namespace nnm::store
