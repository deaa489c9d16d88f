#include "reefmap/datasets/io/quoted_bytes.h"

#include <algorithm>

namespace reefmap {

std::string QuoteBytes(std::string_view text, std::size_t from, std::size_t max_chars) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  const std::size_t begin = std::min(from, text.size());
  const std::size_t end = begin + std::min(max_chars, text.size() - begin);
  for (std::size_t i = begin; i < end; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out.push_back(static_cast<char>(c));
    } else {
      out += "\\x";
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  if (end < text.size()) out += "… (" + std::to_string(text.size() - end) + " more bytes)";
  return out;
}

}  // namespace reefmap
