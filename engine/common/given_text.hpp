#pragma once
// A name the user gave, quoted for an error message: at most 64 bytes of it (cut between UTF-8 characters) and its
// length when longer, so that a megabyte-long preset name does not come back whole.
#include <string>
#include <string_view>

namespace nnm {

inline std::string quoted_given(std::string_view text) {
  constexpr std::size_t kShownBytes = 64;
  if (text.size() <= kShownBytes) return "'" + std::string(text) + "'";
  std::size_t cut = kShownBytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return "'" + std::string(text.substr(0, cut)) + "...' (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace nnm
