#include "text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace cgda::internal {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

}  // namespace

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = s.find(sep, start);
    if (at == std::string_view::npos) {
      parts.push_back(s.substr(start));
      return parts;
    }
    parts.push_back(s.substr(start, at - start));
    start = at + 1;
  }
}

void split_whitespace(std::string_view s, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && is_space(s[k])) ++k;
    const std::size_t start = k;
    while (k < s.size() && !is_space(s[k])) ++k;
    if (k > start) out->push_back(s.substr(start, k - start));
  }
}

ParseResult parse_double(std::string_view token, double* value) {
  std::string_view t = token;
  if (t.size() > 1 && t.front() == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  if (t.empty()) return ParseResult::not_a_number;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ptr != t.data() + t.size()) return ParseResult::not_a_number;
  if (ec == std::errc::result_out_of_range) return ParseResult::not_finite;
  if (ec != std::errc{}) return ParseResult::not_a_number;
  if (!std::isfinite(v)) return ParseResult::not_finite;
  *value = v;
  return ParseResult::ok;
}

std::string format_double(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  if (ec != std::errc{}) return "?";  // cannot happen: 64 chars hold any double
  return std::string(buf, ptr);
}

std::string excerpt(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  std::size_t cut = max;
  // Back to the start of a UTF-8 sequence (continuation bytes are 10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + "\u2026(" + std::to_string(text.size()) + " bytes)";
}

std::optional<std::size_t> first_invalid_utf8(std::string_view text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char b = byte(i);
    if (b < 0x80) {
      ++i;
      continue;
    }
    // The length of the sequence and the range of its second byte (which
    // rules out overlong forms, surrogates and code points past U+10FFFF).
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) n = 2;
    else if (b == 0xE0) n = 3, lo = 0xA0;
    else if (b == 0xED) n = 3, hi = 0x9F;
    else if (b >= 0xE1 && b <= 0xEF) n = 3;
    else if (b == 0xF0) n = 4, lo = 0x90;
    else if (b >= 0xF1 && b <= 0xF3) n = 4;
    else if (b == 0xF4) n = 4, hi = 0x8F;
    else return i;
    if (i + n > text.size()) return i;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return i;
    for (std::size_t k = 2; k < n; ++k)
      if ((byte(i + k) & 0xC0) != 0x80) return i;
    i += n;
  }
  return std::nullopt;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closest(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    // The distance is at least the length difference: a word far longer or
    // shorter than `c` is no misspelling of it (and a megabyte-long word
    // costs nothing).
    const std::size_t gap = word.size() > c.size() ? word.size() - c.size() : c.size() - word.size();
    if (gap > std::max<std::size_t>(1, std::min(word.size(), c.size()) / 3)) continue;
    const std::size_t d = internal::edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best ? best->size() : 0) / 3);
  if (best && best_d > 0 && best_d <= limit) return best;
  return std::nullopt;
}

std::optional<std::size_t> xml_nesting_beyond(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  const auto skip_past = [&](std::size_t from, std::string_view end) {
    const std::size_t at = text.find(end, from);
    return at == std::string_view::npos ? text.size() : at + end.size();
  };
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = text.substr(i);
    if (rest.starts_with("<!--")) {
      i = skip_past(i + 4, "-->");
    } else if (rest.starts_with("<![CDATA[")) {
      i = skip_past(i + 9, "]]>");
    } else if (rest.starts_with("<?")) {
      i = skip_past(i + 2, "?>");
    } else if (rest.starts_with("<!")) {
      i = skip_past(i + 2, ">");
    } else if (rest.starts_with("</")) {
      if (depth > 0) --depth;
      i = skip_past(i + 2, ">");
    } else {
      // A start tag: to its '>', quotes in attribute values skipped.
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < text.size(); ++j) {
        if (quote) {
          if (text[j] == quote) quote = 0;
        } else if (text[j] == '"' || text[j] == '\'') {
          quote = text[j];
        } else if (text[j] == '>') {
          break;
        }
      }
      const bool self_closing = j < text.size() && j > i && text[j - 1] == '/';
      if (!self_closing && ++depth > max_depth) return i;
      i = j + 1;
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> toml_nesting_beyond(std::string_view text, std::size_t max_depth) {
  std::vector<char> open;  // the [ and { open, across lines
  bool in_key = true;      // where a key may stand: a line's start, after { or a , inside {}
  std::size_t dots = 0;    // dots in this key
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool triple = text.substr(i, 3) == std::string(3, c);
      const std::size_t width = triple ? 3 : 1;
      std::size_t j = i + width;
      for (; j < text.size(); ++j) {
        if (c == '"' && text[j] == '\\') {
          ++j;  // an escape: the next character is never the closing quote
          continue;
        }
        if (!triple && text[j] == '\n') break;  // a string cut short: toml++ says so
        if (text.substr(j, width) == std::string(width, c)) break;
      }
      i = std::min(j + width, text.size()) - 1;
      continue;
    }
    switch (c) {
      case '\n':
        if (open.empty()) {
          in_key = true;
          dots = 0;
        }
        break;
      case '=':
        in_key = false;
        break;
      case '{':
      case '[':
        open.push_back(c);
        if (open.size() > max_depth) return i;
        if (c == '{') {
          in_key = true;
          dots = 0;
        }
        break;
      case '}':
      case ']':
        if (!open.empty()) open.pop_back();
        break;
      case ',':
        if (!open.empty() && open.back() == '{') {
          in_key = true;
          dots = 0;
        }
        break;
      case '.':
        if (in_key && ++dots > max_depth) return i;
        break;
      default:
        break;
    }
  }
  return std::nullopt;
}

}  // namespace cgda::internal
