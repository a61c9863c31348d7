// Text that came from the wire or a file, as a log line or an error shows
// it: at most `max_bytes`, control and non-ASCII bytes as \xNN, so that a
// sender can neither flood nor garble what a person reads.
#pragma once

#include <cstddef>
#include <string>

#include <fmt/format.h>

namespace cgda::dds {

inline std::string wire_text(const std::string& text, std::size_t max_bytes = 64) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c >= 0x20 && c < 0x7f ? std::string(1, static_cast<char>(c)) : fmt::format("\\x{:02x}", c);
  }
  if (text.size() > max_bytes) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

}  // namespace cgda::dds
