// Orderly stops over DDS, with the real binaries and configs: cgda-host
// drives cgda-world through the teo driver (configs/paint-teo.toml) and is
// stopped by SIGINT, or loses its world (SIGKILL), mid-run. Either way the
// report is written, marked incomplete, the summary is published (cgda-echo
// reads it) and, after a signal, no shared-memory file of the host's stays
// in /dev/shm. A report that cannot be written stops the host before any
// command reaches the world. Each case runs in a network namespace of its
// own and, for /dev/shm, a mount namespace with a private tmpfs there, so
// that only this case's participants' files are in it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domain_ids.h"
#include "process_helpers.h"
#include "test_files.h"

namespace cgda::dds {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;

const std::string kWorld = CGDA_WORLD;
const std::string kHost = CGDA_HOST;
const std::string kEcho = CGDA_ECHO;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

// A scratch folder per test case (test_files.h).
fs::path scratch(const std::string& name) { return test::scratch_dir("stop_test", name); }
using test::lines_of;
using test::read;
using test::write;

// Whether a private network and mount namespace with its own /dev/shm can
// be made here; the reason when not.
std::string why_no_private_shm() {
  const test::Run probe = test::run("unshare -n -m sh -c \"mount -t tmpfs tmpfs /dev/shm && ip link set lo up\"", 10);
  if (probe.exit_code == 0) return {};
  return "unshare -n -m with a tmpfs on /dev/shm failed (exit " + std::to_string(probe.exit_code) + "): " + probe.output;
}

// Runs a shell script on DDS domain `domain` in a private network and
// mount namespace (an empty /dev/shm of its own) when possible, else on
// the host's loopback (`isolated` says which).
test::Run run_script(const fs::path& dir, int domain, const std::string& body, int timeout_s, bool* isolated) {
  *isolated = why_no_private_shm().empty();
  write(dir / "run.sh", std::string(*isolated ? "ip link set lo up\nmount -t tmpfs tmpfs /dev/shm\n" : "") +
                            "export CGDA_DOMAIN=" + std::to_string(domain) + "\ncd " + dir.string() + "\n" + body +
                            "\n");
  std::cout << (*isolated ? "[ in private network and mount namespaces ]\n" : "[ on the host's loopback ]\n");
  return test::run(std::string(*isolated ? "unshare -n -m " : "") + "sh " + (dir / "run.sh").string(), timeout_s);
}

// Shell: wait (at most `tenths` / 10 s) until FILE has a line matching the
// grep pattern.
std::string wait_for(const std::string& file, const std::string& pattern, int tenths) {
  return "i=0; until grep -q '" + pattern + "' " + file + " 2>/dev/null; do sleep 0.1; i=$((i+1)); [ $i -ge " +
         std::to_string(tenths) + " ] && break; done\n";
}

// The world, the summary follower, then the host with a long OET (tc 30000:
// 1000 generations a step) so that the stop lands mid-run.
std::string start_world_and_echo() {
  return kWorld + " --config " + (kConfigs / "paint-world.toml").string() +
         " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" + kEcho +
         " cgda/summary --count 1 --duration 80 > summary.jsonl 2> echo.log & s=$!\n" +
         wait_for("world.log", "^\\[cgda-world\\]", 200);
}

std::string start_host() {
  return kHost + " --config " + (kConfigs / "paint-teo.toml").string() +
         " --set robot.max_velocity=2 --set strategy.tc=30000 --set strategy.tcf=30000"
         " --report report.json --log steps.jsonl > host.log 2>&1 & h=$!\n" +
         wait_for("host.log", "^\\[oet\\] goal", 900);
}

std::set<std::string> names_in(const std::string& listing) {
  std::set<std::string> out;
  for (const auto& l : lines_of(listing))
    if (l != "." && l != "..") out.insert(l);
  return out;
}

// The incomplete report and the published summary, alike.
void expect_incomplete(const fs::path& dir, const std::string& reason) {
  ASSERT_TRUE(fs::is_regular_file(dir / "report.json")) << read(dir / "host.log");
  const json report = json::parse(read(dir / "report.json"));
  EXPECT_EQ(report.at("complete"), false);
  EXPECT_THAT(report.at("error").get<std::string>(), HasSubstr(reason));
  EXPECT_GT(report.at("steps").size(), 0u);
  EXPECT_EQ(lines_of(read(dir / "steps.jsonl")).size(), report.at("steps").size());
  const auto summary = lines_of(read(dir / "summary.jsonl"));
  ASSERT_EQ(summary.size(), 1u) << read(dir / "echo.log") << read(dir / "host.log");
  const json s = json::parse(summary[0]);
  EXPECT_EQ(s.at("complete"), false);
  EXPECT_THAT(s.at("error").get<std::string>(), HasSubstr(reason));
  EXPECT_EQ(s.at("evaluations").get<long>(), report.at("evaluations").get<long>());
}

// SIGINT mid-run: exit 130, the record kept, the summary published, the
// host's participants (its own and the teo driver's) deleted: every
// /dev/shm file that appeared with the host is gone once it exited.
TEST(StopOverDds, SigintHoldsWritesTheRecordPublishesTheSummaryAndLeavesNoSharedMemory) {
  const fs::path dir = scratch("sigint");
  const std::string script = start_world_and_echo() + "ls -a /dev/shm > shm-before.txt\n" + start_host() +
                             "ls -a /dev/shm > shm-during.txt\n"
                             "kill -INT $h; wait $h; echo \"host exit $?\"\n"
                             "ls -a /dev/shm > shm-after.txt\n"
                             "wait $s\n"
                             "kill -TERM $w; wait $w; echo \"world exit $?\"\n"
                             "ls -a /dev/shm > shm-end.txt\n";
  bool isolated = false;
  const auto result = run_script(dir, test_domain::kStopSigint, script, 110, &isolated);
  const std::string host_log = read(dir / "host.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 130")) << result.output << host_log << read(dir / "world.log");
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << read(dir / "world.log");
  EXPECT_THAT(host_log, HasSubstr("SIGINT: stopping"));
  expect_incomplete(dir, "stopped by SIGINT");

  if (!isolated) {
    std::cout << "/dev/shm not checked: " << why_no_private_shm() << "\n";
    return;
  }
  // Fast DDS's files: a data segment per participant (fastrtps_GUID, its
  // lock fastrtps_GUID_el) and a port per listening locator
  // (fastrtps_portN, its listener's lock fastrtps_portN_el, a semaphore).
  // A port is shared: a peer that sent to the host keeps the file open
  // until it goes, so the host's ports may stay while the world runs, but
  // their listener's lock may not, and nothing of the host's may stay once
  // the peers are gone too.
  const auto before = names_in(read(dir / "shm-before.txt"));
  const auto during = names_in(read(dir / "shm-during.txt"));
  const auto after = names_in(read(dir / "shm-after.txt"));
  const auto end = names_in(read(dir / "shm-end.txt"));
  std::vector<std::string> hosts, left, left_at_end;
  for (const auto& f : during)
    if (!before.count(f)) hosts.push_back(f);
  for (const auto& f : hosts) {
    const bool shared_port = f.find("fastrtps_port") != std::string::npos && f.find("_el") == std::string::npos;
    if (after.count(f) && !shared_port) left.push_back(f);
    if (end.count(f)) left_at_end.push_back(f);
  }
  std::cout << hosts.size() << " /dev/shm files came with the host: " << testing::PrintToString(hosts) << "\n";
  // The check means something only if the host had files there.
  EXPECT_FALSE(hosts.empty()) << "before: " << read(dir / "shm-before.txt") << "during: " << read(dir / "shm-during.txt");
  EXPECT_TRUE(left.empty()) << "left in /dev/shm by the host: " << testing::PrintToString(left);
  EXPECT_TRUE(left_at_end.empty()) << "left in /dev/shm after every process: " << testing::PrintToString(left_at_end);
}

// The world dies (SIGKILL) mid-run: the joint states go quiet, the run
// fails (exit 1) and the record is the same, with the error in it.
TEST(StopOverDds, ADeadWorldWritesTheIncompleteReportWithTheError) {
  const fs::path dir = scratch("dead_world");
  const std::string script = start_world_and_echo() + start_host() +
                             "kill -KILL $w; wait $w\n"
                             "wait $h; echo \"host exit $?\"\n"
                             "wait $s\n";
  bool isolated = false;
  const auto result = run_script(dir, test_domain::kStopDeadWorld, script, 110, &isolated);
  const std::string host_log = read(dir / "host.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 1")) << result.output << host_log;
  EXPECT_THAT(host_log, HasSubstr("cgda-host: error: teo: "));
  expect_incomplete(dir, "teo: ");
  const json report = json::parse(read(dir / "report.json"));
  // The driver's words for a dead robot side: a stream gone quiet, or
  // nobody reading the commands any more.
  EXPECT_TRUE(std::regex_search(report.at("error").get<std::string>(), std::regex("went quiet|nobody reads")))
      << report.at("error");
}

// --report into a missing folder: the host fails at once (exit 2) and the
// world never gets a command.
TEST(StopOverDds, AnUnwritableReportFailsBeforeAnyCommandReachesTheWorld) {
  const fs::path dir = scratch("report_before_motion");
  const std::string script = kWorld + " --config " + (kConfigs / "paint-world.toml").string() +
                             " --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" +
                             wait_for("world.log", "^\\[cgda-world\\]", 200) + kHost + " --config " +
                             (kConfigs / "paint-teo.toml").string() +
                             " --report /nonexistent/r.json > host.log 2>&1; echo \"host exit $?\"\n"
                             "sleep 1; kill -TERM $w; wait $w\n";
  bool isolated = false;
  const auto result = run_script(dir, test_domain::kStopReportBeforeMotion, script, 60, &isolated);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 2")) << result.output << host_log;
  EXPECT_THAT(host_log, HasSubstr("/nonexistent/r.json: cannot write the run report: its folder '/nonexistent': "
                                  "No such file or directory"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(world_log, m, std::regex(R"(([0-9]+) commands accepted, ([0-9]+) refused; ([0-9]+) motor executions)")))
      << world_log;
  EXPECT_EQ(m[1], "0") << world_log;
  EXPECT_EQ(m[2], "0") << world_log;
  EXPECT_EQ(m[3], "0") << world_log;
  EXPECT_FALSE(fs::exists("/nonexistent"));
}

// SIGINT while the teo driver waits for a robot side that is not there
// (startup_timeout_s = 120): the wait ends with the stop, exit 130, the
// report incomplete with the stop as its reason, not the start-up timeout
// two minutes later.
TEST(StopOverDds, ASigintWhileTheDriverWaitsForTheRobotSideStopsTheWait) {
  const fs::path dir = scratch("waiting_for_the_robot");
  const std::string script = kHost + " --config " + (kConfigs / "paint-teo.toml").string() +
                             " --set robot.startup_timeout_s=120 --report report.json > host.log 2>&1 & h=$!\n"
                             "sleep 2; kill -INT $h; wait $h; echo \"host exit $?\"\n";
  bool isolated = false;
  const auto result = run_script(dir, test_domain::kStopWaitingForTheRobot, script, 60, &isolated);
  const std::string host_log = read(dir / "host.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 130")) << result.output << host_log;
  const json report = json::parse(read(dir / "report.json"));
  EXPECT_EQ(report.at("complete"), false);
  EXPECT_THAT(report.at("error").get<std::string>(), HasSubstr("stopped by SIGINT"));
  EXPECT_EQ(report.at("steps").size(), 0u);
  EXPECT_THAT(host_log, testing::Not(HasSubstr("startup_timeout_s"))) << host_log;
}

}  // namespace
}  // namespace cgda::dds
