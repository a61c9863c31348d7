#include "cgda/dds/ros2.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "cgda/dds/participant.h"
#include "cgda/error.h"

namespace cgda::dds::ros2 {

namespace {

constexpr std::string_view kPrefix = "rt";  // ROS 2's prefix of topics (rq/rr for services)

// ROS 2's rules for a fully qualified name, as rmw validates one.
void check_name(std::string_view full, std::string_view as_written) {
  auto bad = [&](const std::string& why) {
    throw Error("ROS 2 topic name '" + std::string(as_written) + "': " + why);
  };
  if (full.size() < 2) bad("expected a name such as '/joint_states'");
  if (full.back() == '/') bad("must not end with '/'");
  bool token_start = true;
  for (std::size_t i = 1; i < full.size(); ++i) {
    const char c = full[i];
    if (c == '/') {
      if (token_start) bad("must not contain '//'");
      token_start = true;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      bad(std::string("'") + c + "' is not allowed (letters, digits, '_' and '/' only; no '~' or '{}' substitutions)");
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) bad("a name token must not start with a digit");
    token_start = false;
  }
}

// Reads an environment variable holding a domain id; nullopt when unset or empty.
std::optional<int> domain_from_env(const char* variable) {
  const char* env = std::getenv(variable);
  if (env == nullptr || *env == '\0') return std::nullopt;
  const std::string text(env);
  std::size_t used = 0;
  int id = -1;
  try {
    id = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  require(used == text.size() && id >= 0 && id <= kMaxDomainId,
          std::string("environment variable ") + variable + ": expected an integer in 0.." +
              std::to_string(kMaxDomainId) + ", found '" + text + "'");
  return id;
}

}  // namespace

std::string wire_topic(std::string_view ros_topic) {
  std::string full = ros_topic.starts_with('/') ? std::string(ros_topic) : "/" + std::string(ros_topic);
  check_name(full, ros_topic);
  return std::string(kPrefix) + full;
}

std::optional<std::string> ros_topic(std::string_view wire) {
  if (!wire.starts_with(kPrefix) || wire.size() <= kPrefix.size() + 1 || wire[kPrefix.size()] != '/')
    return std::nullopt;
  return std::string(wire.substr(kPrefix.size()));
}

int resolve_domain_id(std::optional<int> configured) {
  if (configured || domain_from_env("CGDA_DOMAIN")) return dds::resolve_domain_id(configured);
  return domain_from_env("ROS_DOMAIN_ID").value_or(0);
}

ros2_msg::Time to_time(std::chrono::system_clock::time_point t) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  ros2_msg::Time out;
  out.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  out.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
  return out;
}

ros2_msg::Time now_time() { return to_time(std::chrono::system_clock::now()); }

double to_seconds(const ros2_msg::Time& t) { return t.sec() + t.nanosec() * 1e-9; }

ros2_msg::Duration to_duration(double seconds) {
  require(std::isfinite(seconds) && seconds >= 0 && seconds < 2147483647.0,
          "a ROS 2 Duration must be finite and >= 0 s, found " + std::to_string(seconds));
  const auto ns = static_cast<long long>(std::llround(seconds * 1e9));
  ros2_msg::Duration out;
  out.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  out.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
  return out;
}

double to_seconds(const ros2_msg::Duration& d) { return d.sec() + d.nanosec() * 1e-9; }

}  // namespace cgda::dds::ros2
