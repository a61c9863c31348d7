// Transport figures on this host's loopback, between two processes (the
// robot side is a forked child, so samples cross the real transports, not
// Fast DDS's intra-process shortcut):
//  1. command -> state round trip: the host writes a JointCommand (command
//     QoS), the robot answers with a JointState echoing its id (sensor QoS);
//     p50 / p99 / max of the time until the host sees that state.
//  2. camera stream: the robot writes 640x480 rgb8 frames as fast as it
//     can (sensor QoS); frames/s written and received, MB/s, latency.
// With --security-dir the two participants use DDS Security (the host side
// identity `host`, the robot side `world`): the cost of authentication,
// access control and encryption on the same figures.
// Prints figures; asserts nothing about time.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"

namespace {

using namespace std::chrono;
using namespace std::chrono_literals;
namespace dds = cgda::dds;
namespace msg = cgda::msg;

const std::string kCommand = dds::topics::joint_command("bench", "rightArm");
const std::string kState = dds::topics::joint_state("bench", "rightArm");
const std::string kCamera = dds::topics::image("bench", "camera");
const std::string kControl = dds::topics::joint_command("bench", "control");  // id 1: start camera, 2: stop

dds::Participant participant(int domain, const std::string& name, const std::optional<dds::SecurityFiles>& security) {
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  options.security = security;
  return dds::Participant(options);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

// The robot side: answers commands with states; streams frames on request.
int robot(int domain, int width, int height, const std::optional<dds::SecurityFiles>& security) {
  auto p = participant(domain, "bench_robot", security);
  dds::Publisher<msg::JointState> states(p, kState, dds::Qos::sensor());
  dds::Publisher<msg::Image> camera(p, kCamera, dds::Qos::sensor());
  msg::JointState state;
  state.part("rightArm");
  std::mutex write_mutex;
  dds::Subscriber<msg::JointCommand> commands(p, kCommand, dds::Qos::command(),
                                              [&](const dds::Received<msg::JointCommand>& c) {
                                                std::lock_guard lock(write_mutex);
                                                state.stamp(dds::now_stamp());
                                                state.names(c.data.names());
                                                state.positions(c.data.positions());
                                                state.command_id(c.data.id());
                                                states.write(state);
                                              });
  dds::Subscriber<msg::JointCommand> control(p, kControl, dds::Qos::command());
  msg::Image frame;
  frame.width(static_cast<uint32_t>(width));
  frame.height(static_cast<uint32_t>(height));
  frame.encoding("rgb8");
  frame.data(std::vector<uint8_t>(static_cast<std::size_t>(width) * height * 3, 0x80));
  std::uint64_t seen = 0;
  const auto give_up = steady_clock::now() + 300s;
  while (steady_clock::now() < give_up) {
    seen = control.wait_for_sample(seen, 100ms);
    auto latest = control.latest();
    if (!latest) continue;
    if (latest->data.id() == 2) break;
    if (latest->data.id() == 1) {
      unsigned long long written = 0;
      while (control.received() == seen) {
        frame.stamp(dds::now_stamp());
        frame.data()[0] = static_cast<uint8_t>(written);
        if (camera.write(frame)) ++written;
      }
      std::fprintf(stderr, "robot: %llu frames written\n", written);
    }
  }
  return 0;
}

void round_trip(const dds::Participant& p, int samples) {
  dds::Publisher<msg::JointCommand> commands(p, kCommand, dds::Qos::command());
  dds::Subscriber<msg::JointState> states(p, kState, dds::Qos::sensor());
  if (!commands.wait_for_matched(1, 10s) || !states.wait_for_matched(1, 10s)) {
    std::fprintf(stderr, "bench: the robot process did not match within 10 s\n");
    return;
  }
  std::this_thread::sleep_for(200ms);  // let the robot's side finish matching too
  msg::JointCommand command;
  command.part("rightArm");
  command.names({"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch", "r_wrist_yaw"});
  command.max_velocity(1.0);
  std::vector<double> rtt_us;
  int lost = 0;
  for (int i = 1; i <= samples; ++i) {
    command.id(static_cast<unsigned long long>(i));
    command.positions({0.001 * i, 0.2, 0.3, 0.4});
    command.stamp(dds::now_stamp());
    const auto seen = states.received();
    const auto start = steady_clock::now();
    commands.write(command);
    bool answered = false;
    auto deadline = start + 1s;
    std::uint64_t count = seen;
    while (steady_clock::now() < deadline) {
      count = states.wait_for_sample(count, deadline - steady_clock::now());
      auto latest = states.latest();
      if (latest && latest->data.command_id() == static_cast<unsigned long long>(i)) {
        rtt_us.push_back(duration<double, std::micro>(latest->arrival - start).count());
        answered = true;
        break;
      }
    }
    if (!answered) ++lost;
  }
  std::printf("command -> state round trip, %d samples: p50 %.1f us, p99 %.1f us, max %.1f us, lost %d\n", samples,
              percentile(rtt_us, 0.5), percentile(rtt_us, 0.99), percentile(rtt_us, 1.0), lost);
}

void camera_stream(const dds::Participant& p, int width, int height, double seconds) {
  std::mutex mutex;
  std::vector<double> latency_ms;
  std::size_t bytes = 0;
  dds::Subscriber<msg::Image> frames(p, kCamera, dds::Qos::sensor(), [&](const dds::Received<msg::Image>& f) {
    const double now = dds::to_seconds(dds::now_stamp());
    std::lock_guard lock(mutex);
    latency_ms.push_back((now - dds::to_seconds(f.data.stamp())) * 1e3);
    bytes += f.data.data().size();
  });
  dds::Publisher<msg::JointCommand> control(p, kControl, dds::Qos::command());
  if (!frames.wait_for_matched(1, 10s) || !control.wait_for_matched(1, 10s)) {
    std::fprintf(stderr, "bench: the camera did not match within 10 s\n");
    return;
  }
  std::this_thread::sleep_for(200ms);
  msg::JointCommand start;
  start.id(1);
  control.write(start);
  std::this_thread::sleep_for(duration<double>(seconds));
  msg::JointCommand stop_stream;
  stop_stream.id(3);  // not 1: the robot stops streaming and waits
  control.write(stop_stream);
  std::this_thread::sleep_for(300ms);
  std::lock_guard lock(mutex);
  const double fps = static_cast<double>(latency_ms.size()) / seconds;
  std::printf("camera %dx%d rgb8 (%.2f MB a frame), %.1f s: received %zu frames = %.1f frames/s, %.1f MB/s, "
              "latency p50 %.2f ms, p99 %.2f ms\n",
              width, height, width * height * 3 / 1e6, seconds, latency_ms.size(), fps,
              static_cast<double>(bytes) / seconds / 1e6, percentile(latency_ms, 0.5), percentile(latency_ms, 0.99));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cgda-dds-bench: DDS round trip and camera stream on loopback, between two processes"};
  cgda::cli::setup(app, "cgda-dds-bench");
  std::optional<int> domain_option;
  int samples = 1000;
  double seconds = 3;
  int width = 640;
  int height = 480;
  app.add_option("--domain,-d", domain_option, "DDS domain id (default: env CGDA_DOMAIN, else 0)")->check(CLI::Range(0, dds::kMaxDomainId));
  app.add_option("--samples", samples, "command round trips")->check(CLI::Range(1, 10000000));
  app.add_option("--duration,-t", seconds, "camera stream duration [s]")->check(cgda::cli::kPositiveSeconds);
  // Bounded so that width * height * 3 (a frame's bytes) fits an int.
  app.add_option("--width", width, "frame width [pixel]")->check(CLI::Range(1, 8192));
  app.add_option("--height", height, "frame height [pixel]")->check(CLI::Range(1, 8192));
  std::string security_dir;
  app.add_option("--security-dir", security_dir,
                 "DDS Security with the files scripts/make-dds-security.sh made in DIR (identities host and\n"
                 "world); default: off");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  int domain = 0;
  std::optional<dds::SecurityFiles> host_security, world_security;
  try {
    domain = dds::resolve_domain_id(domain_option);
    if (!security_dir.empty()) {
      host_security = dds::SecurityFiles::from_options(security_dir, "host", "host");
      world_security = dds::SecurityFiles::from_options(security_dir, "world", "world");
    }
  } catch (const std::exception& e) {
    return cgda::cli::usage_error(app, e.what());
  }
  // Fork before any DDS thread exists.
  const pid_t child = fork();
  if (child < 0) {
    std::perror("fork");
    return 1;
  }
  if (child == 0) _exit(robot(domain, width, height, world_security));
  int rc = 0;
  {
    std::printf("DDS Security: %s\n", host_security ? ("on, " + security_dir).c_str() : "off");
    auto p = participant(domain, "bench_host", host_security);
    round_trip(p, samples);
    camera_stream(p, width, height, seconds);
    dds::Publisher<msg::JointCommand> control(p, kControl, dds::Qos::command());
    control.wait_for_matched(1, 5s);
    msg::JointCommand quit;
    quit.id(2);
    control.write(quit);
    std::this_thread::sleep_for(200ms);
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) rc = 1;
  return rc;
}
