#pragma once
// Bytes of a damaged file, quoted for an error message.
//
// Every reader that names the offending text of a header or line in its message (the .npy
// header, the PLY mesh and map headers, TUM index and trajectory tokens) quotes it through
// QuoteBytes: at most `max_chars` bytes, each printable ASCII byte as itself and every other byte
// (control characters, bytes ≥ 0x7F of binary or of UTF-8) as \xNN in lower-case hex, then
// "… (N more bytes)" when the text was cut. A message stays one short printable line however
// much binary the file holds where text was expected.

#include <cstddef>
#include <string_view>
#include <string>

namespace reefmap {

inline constexpr std::size_t kQuotedBytesDefaultMax = 80;

// At most `max_chars` bytes of `text` starting at byte `from` (past the end: empty), quoted as
// above; the "more bytes" count is of the bytes after the cut.
std::string QuoteBytes(std::string_view text, std::size_t from = 0,
                       std::size_t max_chars = kQuotedBytesDefaultMax);

}  // namespace reefmap
