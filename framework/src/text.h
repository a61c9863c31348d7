// Private to libcgda: the few text routines the model and demonstration files
// need, locale-independent and exact (std::from_chars / std::to_chars).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cgda::internal {

std::string_view trim(std::string_view s);

// Splits on `sep`, keeping empty pieces ("a,,b" -> "a", "", "b").
std::vector<std::string_view> split(std::string_view s, char sep);

// Splits on runs of white space (space, tab, CR, ...); `out` is reused.
void split_whitespace(std::string_view s, std::vector<std::string_view>* out);

enum class ParseResult { ok, not_a_number, not_finite };

// The whole token must be a decimal number (an optional leading '+' is
// accepted); "nan", "inf" and values out of double range are not_finite.
ParseResult parse_double(std::string_view token, double* value);

// Shortest text that reads back as the same double, bit for bit.
std::string format_double(double value);

// At most `max` bytes of `text` for an error message: longer text is cut
// (not inside a UTF-8 sequence) and marked "…(N bytes)", N its whole size,
// so that a message never echoes megabytes of bad input.
inline constexpr std::size_t kExcerptBytes = 80;
std::string excerpt(std::string_view text, std::size_t max = kExcerptBytes);

// The offset of the first byte that does not belong to well-formed UTF-8
// (a stray continuation byte, a sequence cut short, an overlong form, a
// surrogate, beyond U+10FFFF); none when all of `text` is UTF-8.
std::optional<std::size_t> first_invalid_utf8(std::string_view text);

// The offset of the first XML element start tag at which elements are
// nested more than `max_depth` deep (comments, CDATA, declarations and
// processing instructions skipped, self-closing tags not counted); none when
// the text never nests that deep. For refusing a document before a
// recursive parser (TinyXML) sees it; it checks nothing else.
std::optional<std::size_t> xml_nesting_beyond(std::string_view text, std::size_t max_depth);

// The offset in TOML text where tables, arrays or dotted keys go deeper
// than `max_depth` (strings and comments skipped): a key of more than
// max_depth dotted parts, or arrays and inline tables nested deeper; none
// when it never does. For refusing a document before toml++, which parses
// nesting by recursion, sees it.
std::optional<std::size_t> toml_nesting_beyond(std::string_view text, std::size_t max_depth);

// Levenshtein distance, for "did you mean" in config and plugin errors.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest `word` by edit_distance, when it is near enough to
// be a misspelling (at most a third of the shorter word's letters, at least
// one) and not `word` itself; none otherwise.
std::optional<std::string> closest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace cgda::internal
