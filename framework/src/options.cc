#include "cgda/options.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cgda/error.h"

namespace cgda {
namespace {

std::string number_text(double v) { return fmt::format("{}", v); }

// The range as a reader sees it: "1 to 1000000", "in (0, 2]", "at least 0".
std::string range_text(const KeyInfo& info) {
  const bool has_lo = info.min || info.above;
  const std::string lo = info.above ? number_text(*info.above) : info.min ? number_text(*info.min) : "";
  if (has_lo && info.max) {
    if (info.above) return fmt::format("in ({}, {}]", lo, number_text(*info.max));
    return fmt::format("{} to {}", lo, number_text(*info.max));
  }
  if (info.above) return "> " + lo;
  if (info.min) return "at least " + lo;
  if (info.max) return "at most " + number_text(*info.max);
  if (!info.choices.empty()) return fmt::format("one of {}", fmt::join(info.choices, ", "));
  if (info.count) return fmt::format("{} values", *info.count);
  return {};
}

// The narrowest integers [lo, hi] of the declared range within T's.
template <class T>
std::pair<T, T> integer_range(const KeyInfo& info) {
  double lo = static_cast<double>(std::numeric_limits<T>::min());
  double hi = static_cast<double>(std::numeric_limits<T>::max());
  if (info.min) lo = std::max(lo, std::ceil(*info.min));
  if (info.above) lo = std::max(lo, std::floor(*info.above) + 1);
  if (info.max) hi = std::min(hi, std::floor(*info.max));
  return {lo <= static_cast<double>(std::numeric_limits<T>::min()) ? std::numeric_limits<T>::min()
                                                                     : static_cast<T>(lo),
          hi >= static_cast<double>(std::numeric_limits<T>::max()) ? std::numeric_limits<T>::max()
                                                                     : static_cast<T>(hi)};
}

// A number read from the config against min, max and above.
double read_number(const Config& c, std::string_view name, double def, const KeyInfo& info) {
  // A closed range is the Config's own check (and its --list-keys type).
  const double v = info.min && info.max && !info.above ? c.get_number(name, def, *info.min, *info.max)
                                                       : c.get_number(name, def);
  if (!std::isfinite(v)) c.fail(name, fmt::format("expected a finite number, found {}", v));
  if ((info.min && v < *info.min) || (info.max && v > *info.max) || (info.above && !(v > *info.above)))
    c.fail(name, fmt::format("expected a number {}, found {}", range_text(info), v));
  return v;
}

void check_choice(const Config& c, std::string_view name, const std::string& v, const KeyInfo& info) {
  if (info.choices.empty() || std::find(info.choices.begin(), info.choices.end(), v) != info.choices.end()) return;
  c.fail(name, fmt::format("expected one of {}, found \"{}\"", fmt::join(info.choices, ", "), v));
}

}  // namespace

Keys::Keys(const Config& config) : mode_(Mode::read), config_(&config) {}
Keys::Keys(std::vector<KeySpec>& out) : mode_(Mode::declare), out_(&out) {}
Keys::Keys(std::string_view who) : mode_(Mode::check), who_(who) {}

void Keys::declare(std::string_view name, std::string type, std::string default_value, std::string_view doc,
                   const KeyInfo& info) {
  std::string meaning(doc);
  if (type == "numbers" || type == "strings") {
    // A list: its length, then what each element may be.
    KeyInfo each = info;
    each.count.reset();
    if (info.count) meaning += fmt::format(", {} values", *info.count);
    const std::string range = range_text(each);
    if (!range.empty()) meaning += ", each " + range;
  } else {
    const std::string range = range_text(info);
    if (!range.empty()) meaning += ", " + range;
  }
  if (!info.absent.empty()) meaning += fmt::format(" (default: {})", info.absent);
  out_->push_back({std::string(name), std::move(type), std::move(default_value), std::string(info.unit),
                   std::move(meaning), info.required});
}

void Keys::check_number(std::string_view name, double v, const KeyInfo& info, bool integer) const {
  const bool inside = std::isfinite(v) && (!info.min || v >= *info.min) && (!info.max || v <= *info.max) &&
                      (!info.above || v > *info.above);
  if (!inside)
    throw Error(fmt::format("{}: key '{}': expected {} {}, found {}", who_, name, integer ? "an integer" : "a number",
                            range_text(info).empty() ? "that is finite" : range_text(info), v));
}

void Keys::operator()(std::string_view name, bool& value, std::string_view doc, const KeyInfo& info) {
  switch (mode_) {
    case Mode::read: value = config_->get_bool(name, value); break;
    case Mode::declare: declare(name, "bool", value ? "true" : "false", doc, info); break;
    case Mode::check: break;
  }
}

void Keys::operator()(std::string_view name, int& value, std::string_view doc, const KeyInfo& info) {
  const auto [lo, hi] = integer_range<int>(info);
  switch (mode_) {
    case Mode::read: value = config_->get_int_as<int>(name, value, lo, hi); break;
    case Mode::declare: declare(name, "integer", std::to_string(value), doc, info); break;
    case Mode::check: check_number(name, value, info, true); break;
  }
}

void Keys::operator()(std::string_view name, std::int64_t& value, std::string_view doc, const KeyInfo& info) {
  const auto [lo, hi] = integer_range<std::int64_t>(info);
  switch (mode_) {
    case Mode::read: value = config_->get_int(name, value, lo, hi); break;
    case Mode::declare: declare(name, "integer", std::to_string(value), doc, info); break;
    case Mode::check: check_number(name, static_cast<double>(value), info, true); break;
  }
}

void Keys::operator()(std::string_view name, double& value, std::string_view doc, const KeyInfo& info) {
  switch (mode_) {
    case Mode::read: value = read_number(*config_, name, value, info); break;
    case Mode::declare: declare(name, "number", number_text(value), doc, info); break;
    case Mode::check: check_number(name, value, info, false); break;
  }
}

void Keys::operator()(std::string_view name, std::string& value, std::string_view doc, const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (!info.required)
        value = info.choices.empty() ? config_->get_string(name, value) : config_->get_choice(name, value, info.choices);
      else {
        value = config_->get_string(name);
        check_choice(*config_, name, value, info);  // get_choice would take a default
      }
      break;
    case Mode::declare: declare(name, "string", info.required ? "" : fmt::format("\"{}\"", value), doc, info); break;
    case Mode::check:
      if (!info.choices.empty() && std::find(info.choices.begin(), info.choices.end(), value) == info.choices.end())
        throw Error(fmt::format("{}: key '{}': expected one of {}, found \"{}\"", who_, name,
                                fmt::join(info.choices, ", "), value));
      break;
  }
}

void Keys::operator()(std::string_view name, std::optional<int>& value, std::string_view doc, const KeyInfo& info) {
  const auto [lo, hi] = integer_range<int>(info);
  switch (mode_) {
    case Mode::read:
      if (config_->has(name)) value = config_->get_int_as<int>(name, lo, lo, hi);
      break;
    case Mode::declare: declare(name, "integer", value ? std::to_string(*value) : "", doc, info); break;
    case Mode::check:
      if (value) check_number(name, *value, info, true);
      break;
  }
}

void Keys::operator()(std::string_view name, std::optional<double>& value, std::string_view doc,
                      const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (config_->has(name)) {
        const double def = info.min ? *info.min : info.max ? *info.max : info.above ? *info.above + 1 : 0.0;
        value = read_number(*config_, name, def, info);
      }
      break;
    case Mode::declare: declare(name, "number", value ? number_text(*value) : "", doc, info); break;
    case Mode::check:
      if (value) check_number(name, *value, info, false);
      break;
  }
}

void Keys::operator()(std::string_view name, std::optional<std::vector<std::string>>& value, std::string_view doc,
                      const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (config_->has(name)) {
        value = config_->get_strings(name);
        for (std::size_t i = 0; i < value->size(); ++i)
          check_choice(*config_, fmt::format("{}[{}]", name, i), (*value)[i], info);
      }
      break;
    case Mode::declare: {
      std::string def;
      if (value) def = fmt::format("[{}]", fmt::join(*value, ", "));
      declare(name, "strings", def, doc, info);
      break;
    }
    case Mode::check:
      if (value && !info.choices.empty())
        for (const auto& v : *value)
          if (std::find(info.choices.begin(), info.choices.end(), v) == info.choices.end())
            throw Error(fmt::format("{}: key '{}': expected each of one of {}, found \"{}\"", who_, name,
                                    fmt::join(info.choices, ", "), v));
      break;
  }
}

void Keys::operator()(std::string_view name, std::vector<std::string>& value, std::string_view doc,
                      const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (info.required || config_->has(name)) {
        value = config_->get_strings(name);
        for (std::size_t i = 0; i < value.size(); ++i)
          check_choice(*config_, fmt::format("{}[{}]", name, i), value[i], info);
        if (info.count && value.size() != *info.count)
          config_->fail(name, fmt::format("expected {} strings, found {}", *info.count, value.size()));
      }
      break;
    case Mode::declare: {
      std::vector<std::string> quoted;
      for (const auto& v : value) quoted.push_back(fmt::format("\"{}\"", v));
      declare(name, "strings", info.required ? "" : fmt::format("[{}]", fmt::join(quoted, ", ")), doc, info);
      break;
    }
    case Mode::check:
      if (info.count && value.size() != *info.count)
        throw Error(fmt::format("{}: key '{}': expected {} strings, found {}", who_, name, *info.count, value.size()));
      break;
  }
}

void Keys::operator()(std::string_view name, std::vector<double>& value, std::string_view doc, const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (info.required || config_->has(name)) {
        value = config_->get_numbers(name);
        if (info.count && value.size() != *info.count)
          config_->fail(name, fmt::format("expected {} numbers, found {}", *info.count, value.size()));
        KeyInfo each = info;
        each.count.reset();
        for (std::size_t i = 0; i < value.size(); ++i) {
          const double v = value[i];
          if (!std::isfinite(v) || (info.min && v < *info.min) || (info.max && v > *info.max) ||
              (info.above && !(v > *info.above)))
            config_->fail(fmt::format("{}[{}]", name, i),
                          fmt::format("expected a finite number{}{}, found {}", range_text(each).empty() ? "" : " ",
                                      range_text(each), v));
        }
      }
      break;
    case Mode::declare: {
      std::vector<std::string> texts;
      for (const double v : value) texts.push_back(number_text(v));
      declare(name, "numbers", info.required ? "" : fmt::format("[{}]", fmt::join(texts, ", ")), doc, info);
      break;
    }
    case Mode::check:
      if (info.count && value.size() != *info.count)
        throw Error(fmt::format("{}: key '{}': expected {} numbers, found {}", who_, name, *info.count, value.size()));
      for (const double v : value) {
        KeyInfo each = info;
        each.count.reset();
        check_number(name, v, each, false);
      }
      break;
  }
}

void Keys::operator()(std::string_view name, std::filesystem::path& value, std::string_view doc,
                      const KeyInfo& info) {
  switch (mode_) {
    case Mode::read:
      if (info.required || config_->has(name)) value = config_->get_path(name, info.must_exist);
      break;
    case Mode::declare:
      declare(name, "path", info.required || value.empty() ? "" : fmt::format("\"{}\"", value.string()), doc, info);
      break;
    case Mode::check: break;
  }
}

}  // namespace cgda
