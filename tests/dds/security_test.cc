// DDS Security on the robot link (docs/dds.md, "Security"): the files of
// scripts/make-dds-security.sh, the [dds.security] table, and the secured
// link with the real binaries and configs. A participant without
// credentials, or with a certificate from a CA nobody trusts, sees nothing
// and moves nothing; an authenticated tool reads but cannot command; the
// secured paint run (paint-world-secure.toml + paint-teo-secure.toml)
// completes. The certificates are made here, in the build tree, per test
// case. Each case that runs participants re-runs itself in a network
// namespace of its own when the machine allows it (only `lo`: nothing
// leaks, parallel cases cannot hear each other), else on the host's
// loopback; each on its own domain (80..89).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/security.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "domain_ids.h"
#include "process_helpers.h"

extern char** environ;

namespace cgda::dds {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::AllOf;
using testing::HasSubstr;
using testing::Not;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kWorld = CGDA_WORLD;
const std::string kHost = CGDA_HOST;
const std::string kEcho = CGDA_ECHO;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";
const fs::path kScript = fs::path(CGDA_SOURCE_DIR) / "scripts" / "make-dds-security.sh";
const std::vector<std::string> kArm = {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                                       "r_elbow_pitch",    "r_wrist_yaw",     "r_wrist_pitch"};

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

bool in_namespace() { return std::getenv("CGDA_SECURITY_TEST_NETNS") != nullptr; }

// A scratch folder per test case, with the security files made in certs/.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CGDA_BINARY_DIR) / "tests" / "dds" / "security_test" / name;
  if (in_namespace()) return dir;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The re-run in a network namespace (below) finds them made.
fs::path make_certs(const fs::path& dir) {
  const fs::path certs = dir / "certs";
  if (in_namespace()) return certs;
  const auto made = test::run("bash " + kScript.string() + " " + certs.string(), 60);
  EXPECT_EQ(made.exit_code, 0) << made.output;
  return certs;
}


// Runs the current test case again in a private network namespace, when
// the machine allows one; true when it did (the caller returns: the child's
// result is this one's). False: run here, on the host's loopback.
bool rerun_in_namespace() {
  if (in_namespace()) return false;
  if (const auto why = test::why_no_network_namespace(); !why.empty()) {
    std::cout << "[ on the host's loopback: " << why << " ]\n";
    return false;
  }
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const auto result =
      test::run("unshare -n sh -c \"ip link set lo up && CGDA_SECURITY_TEST_NETNS=1 exec " + self +
                    " --gtest_filter=" + info->test_suite_name() + "." + info->name() + "\"",
                150);
  std::cout << "[ in a private network namespace ]\n" << result.output;
  EXPECT_EQ(result.exit_code, 0) << "the test case failed in its network namespace (output above)";
  EXPECT_THAT(result.output, HasSubstr("[  PASSED  ] 1 test"));
  return true;
}

// A background process (argv, with extra environment), stopped with
// SIGTERM when the test is over; its output in `log`.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::vector<std::string>& env, const fs::path& log) {
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
    environment.insert(environment.end(), env.begin(), env.end());
    std::vector<char*> argv, envp;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    for (const auto& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() { stop(); }
  bool running() const { return pid_ > 0; }
  // SIGTERM, then the exit status (-1 when it died of a signal or never ran).
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 100 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(50ms);
    if (::waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

std::vector<std::string> security_env(const fs::path& certs, int domain) {
  return {"CGDA_SECURITY_DIR=" + certs.string(), "CGDA_DOMAIN=" + std::to_string(domain)};
}

// The secured world (configs/paint-world-secure.toml, identity world).
std::unique_ptr<Child> secured_world(const fs::path& dir, const fs::path& certs, int domain) {
  return std::make_unique<Child>(
      std::vector<std::string>{kWorld, "--config", (kConfigs / "paint-world-secure.toml").string(), "--set",
                               "robot.progress_period_s=0"},
      security_env(certs, domain), dir / "world.log");
}

ParticipantOptions secured(const fs::path& certs, const std::string& identity, int domain) {
  ParticipantOptions o;
  o.domain_id = domain;
  o.name = "security_test_" + identity;
  o.security = SecurityFiles::in_folder(certs, identity);
  return o;
}

// Every writer this participant's discovery saw (Fast DDS also reports the
// participant's own readers: readers say nothing of the link).
struct Seen {
  std::mutex mutex;
  std::set<std::string> topics;
  std::function<void(const DiscoveredEndpoint&)> callback() {
    return [this](const DiscoveredEndpoint& e) {
      std::lock_guard lock(mutex);
      if (e.kind == DiscoveredEndpoint::Kind::writer) topics.insert(e.topic + " (writer " + e.guid + ")");
    };
  }
  std::string robot_writers() {
    std::lock_guard lock(mutex);
    std::string out;
    for (const auto& t : topics)
      if (t.rfind("teo/", 0) == 0) out += t + " ";
    return out;
  }
};

// The right arm's joint positions of the newest state, in kArm order.
std::vector<double> arm_of(const msg::JointState& s) {
  std::vector<double> out;
  for (const auto& joint : kArm)
    for (std::size_t i = 0; i < s.names().size(); ++i)
      if (s.names()[i] == joint) out.push_back(s.positions()[i]);
  return out;
}

msg::JointCommand arm_command(unsigned long long id, std::vector<double> positions) {
  msg::JointCommand c;
  c.stamp(now_stamp());
  c.part("rightArm");
  c.id(id);
  c.names(kArm);
  c.positions(std::move(positions));
  c.max_velocity(1.0);
  return c;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return INFINITY;
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// The script makes every file, signed, and a second run keeps them as they are.
TEST(MakeDdsSecurity, MakesSignedFilesOnceAndRefusesABadFolder) {
  const fs::path dir = scratch("script");
  const fs::path certs = make_certs(dir);
  for (const std::string f : {"ca.cert.pem", "governance.p7s", "host.cert.pem", "host.key.pem", "host.permissions.p7s",
                              "world.cert.pem", "world.key.pem", "world.permissions.p7s", "tool.cert.pem",
                              "tool.key.pem", "tool.permissions.p7s", "rogue/ca.cert.pem", "rogue/rogue.cert.pem",
                              "rogue/rogue.permissions.p7s"})
    EXPECT_TRUE(fs::is_regular_file(certs / f)) << f;
  // Signed by the CA (S/MIME, as DDS Security reads them), and the CA
  // signed the identities; the rogue's CA did not sign anything of ours.
  const auto verified = test::run("cd " + certs.string() +
                                  " && openssl smime -verify -in host.permissions.p7s -CAfile ca.cert.pem -out "
                                  "/dev/null && openssl verify -CAfile ca.cert.pem tool.cert.pem");
  EXPECT_EQ(verified.exit_code, 0) << verified.output;
  const auto rogue = test::run("openssl verify -CAfile " + (certs / "ca.cert.pem").string() + " " +
                               (certs / "rogue" / "rogue.cert.pem").string());
  EXPECT_NE(rogue.exit_code, 0) << rogue.output;
  // Who may publish what.
  const std::string host = read(certs / "host.permissions.xml"), world = read(certs / "world.permissions.xml"),
                    tool = read(certs / "tool.permissions.xml");
  EXPECT_THAT(host, AllOf(HasSubstr("<subject_name>CN=host,O=cgda</subject_name>"),
                          HasSubstr("<topic>*/*/command</topic>"), Not(HasSubstr("*/*/state"))));
  EXPECT_THAT(world, AllOf(HasSubstr("<topic>*/*/state</topic>"), HasSubstr("<topic>*/*/rgb</topic>"),
                           HasSubstr("<topic>*/*/wrench</topic>"), Not(HasSubstr("command"))));
  EXPECT_THAT(tool, AllOf(Not(HasSubstr("<publish>")), HasSubstr("<subscribe>")));
  EXPECT_THAT(read(certs / "governance.xml"),
              AllOf(HasSubstr("<allow_unauthenticated_participants>false"),
                    HasSubstr("<discovery_protection_kind>ENCRYPT"), HasSubstr("<rtps_protection_kind>ENCRYPT"),
                    HasSubstr("<liveliness_protection_kind>ENCRYPT"), HasSubstr("<data_protection_kind>ENCRYPT")));

  // Idempotent: nothing is made again.
  const auto key = read(certs / "host.key.pem"), signed_permissions = read(certs / "host.permissions.p7s");
  const auto again = test::run("bash " + kScript.string() + " " + certs.string(), 60);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read(certs / "host.key.pem"), key);
  EXPECT_EQ(read(certs / "host.permissions.p7s"), signed_permissions);

  // A file where the folder should be, or no argument: a clear error.
  write(dir / "a-file", "x");
  const auto on_file = test::run("bash " + kScript.string() + " " + (dir / "a-file").string());
  EXPECT_EQ(on_file.exit_code, 1);
  EXPECT_THAT(on_file.output, HasSubstr("exists and is not a folder"));
  const auto no_arg = test::run("bash " + kScript.string());
  EXPECT_EQ(no_arg.exit_code, 1);
  EXPECT_THAT(no_arg.output, HasSubstr("usage: scripts/make-dds-security.sh DIR"));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// [dds.security]: a missing file names the file and the key; no folder
// names `dir` and CGDA_SECURITY_DIR; another identity's permissions do not
// make a participant.
TEST(DdsSecurityConfig, MissingFilesNameTheFileAndTheKey) {
  const fs::path dir = scratch("config");
  const fs::path certs = make_certs(dir);
  ::unsetenv("CGDA_SECURITY_DIR");
  const auto options = [&](const std::string& table) {
    return ParticipantOptions::from_config(Config::parse("[dds.security]\n" + table, (dir / "run.toml").string())
                                               .section("dds"));
  };
  const ParticipantOptions ok = options("dir = \"" + certs.string() + "\"\nidentity = \"tool\"\n");
  ASSERT_TRUE(ok.security.has_value());
  EXPECT_EQ(ok.security->permissions, certs / "tool.permissions.p7s");
  EXPECT_EQ(ok.security->identity_ca, certs / "ca.cert.pem");

  EXPECT_THAT(error_of([&] { options("identity = \"host\"\n"); }),
              AllOf(HasSubstr("dds.security.dir"), HasSubstr("CGDA_SECURITY_DIR"), HasSubstr("make-dds-security.sh")));
  EXPECT_THAT(error_of([&] { options("dir = \"" + certs.string() + "\"\nidentity = \"nobody\"\n"); }),
              AllOf(HasSubstr("dds.security.identity"), HasSubstr((certs / "nobody.cert.pem").string()),
                    HasSubstr("does not exist")));
  EXPECT_THAT(error_of([&] {
                options("dir = \"" + certs.string() + "\"\nidentity = \"host\"\ngovernance = \"missing.p7s\"\n");
              }),
              AllOf(HasSubstr("dds.security.governance"), HasSubstr((dir / "missing.p7s").string()),
                    HasSubstr("does not exist")));
  EXPECT_THAT(error_of([&] { options("dir = \"" + certs.string() + "\"\nidentity = \"../host\"\n"); }),
              HasSubstr("dds.security.identity"));
  // The folder from the environment.
  ::setenv("CGDA_SECURITY_DIR", certs.c_str(), 1);
  EXPECT_EQ(options("identity = \"world\"\n").security->identity_certificate, certs / "world.cert.pem");
  ::setenv("CGDA_SECURITY_DIR", (dir / "nowhere").c_str(), 1);
  EXPECT_THAT(error_of([&] { options("identity = \"world\"\n"); }),
              AllOf(HasSubstr("nowhere"), HasSubstr("CGDA_SECURITY_DIR"), HasSubstr("is not a folder")));
  ::unsetenv("CGDA_SECURITY_DIR");

  // The tool's certificate with the host's permissions: refused at once.
  if (rerun_in_namespace()) return;
  ParticipantOptions forged = secured(certs, "tool", test_domain::kSecurityConfig);
  forged.security->permissions = certs / "host.permissions.p7s";
  EXPECT_THAT(error_of([&] { Participant p(forged); }),
              AllOf(HasSubstr("could not create a participant"), HasSubstr("DDS Security with identity 'tool'"),
                    HasSubstr("the permissions document '" + (certs / "host.permissions.p7s").string() +
                              "' grants nothing to the identity certificate's subject 'CN=tool,O=cgda'")));
}

// Each credential fault that Fast DDS refuses at a participant's creation
// is named in cgda's words: which file failed which check (Fast DDS itself
// says only that it could not make the participant).
TEST(DdsSecurityConfig, ACredentialFaultNamesTheFileAndTheCheck) {
  const fs::path dir = scratch("faults");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  write(dir / "garbage.pem", "not a certificate\n");
  // tool.permissions.p7s with one byte of its signed XML changed.
  std::string tampered = read(certs / "tool.permissions.p7s");
  const auto at = tampered.find("<subject_name>CN=tool");
  ASSERT_NE(at, std::string::npos);
  tampered[at + std::string("<subject_name>CN=").size()] = 'T';
  write(dir / "tampered.permissions.p7s", tampered);

  const auto fault = [&](const std::function<void(SecurityFiles&)>& change) {
    ParticipantOptions o = secured(certs, "tool", test_domain::kSecurityConfig);
    change(*o.security);
    return error_of([&] { Participant p(o); });
  };
  const auto named = [](const fs::path& file) { return "'" + file.string() + "'"; };
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.identity_certificate = dir / "garbage.pem"; }),
              HasSubstr("the identity certificate " + named(dir / "garbage.pem") + " is not a PEM certificate"));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.identity_ca = dir / "garbage.pem"; }),
              HasSubstr("the identity CA certificate " + named(dir / "garbage.pem") + " is not a PEM certificate"));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.private_key = dir / "garbage.pem"; }),
              HasSubstr("the private key " + named(dir / "garbage.pem") + " is not an unencrypted PEM private key"));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.private_key = certs / "world.key.pem"; }),
              HasSubstr("the private key " + named(certs / "world.key.pem") +
                        " is not the key of the identity certificate " + named(certs / "tool.cert.pem")));
  EXPECT_THAT(fault([&](SecurityFiles& f) {
                f.identity_certificate = certs / "rogue" / "rogue.cert.pem";
                f.private_key = certs / "rogue" / "rogue.key.pem";
              }),
              HasSubstr("the identity certificate " + named(certs / "rogue" / "rogue.cert.pem") +
                        " does not verify against the identity CA " + named(certs / "ca.cert.pem") + ": "));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.governance = certs / "rogue" / "governance.p7s"; }),
              HasSubstr("the governance document " + named(certs / "rogue" / "governance.p7s") +
                        " is not signed by the permissions CA " + named(certs / "ca.cert.pem")));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.permissions = dir / "tampered.permissions.p7s"; }),
              HasSubstr("the permissions document " + named(dir / "tampered.permissions.p7s") +
                        " is not signed by the permissions CA"));
  EXPECT_THAT(fault([&](SecurityFiles& f) { f.permissions = dir / "garbage.pem"; }),
              HasSubstr("the permissions document " + named(dir / "garbage.pem") + " is not an S/MIME signed document"));
  // The set as made: a participant.
  EXPECT_EQ(fault([](SecurityFiles&) {}), "(no error)");
}

// An unauthenticated participant discovers none of the secured world's
// endpoints and receives none of its states or images, while an
// authenticated tool receives both (so the world was publishing).
TEST(DdsSecurityLink, AnUnauthenticatedParticipantDiscoversAndReadsNothing) {
  const fs::path dir = scratch("unauthenticated");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const int domain = test_domain::kSecurityUnauthenticated;
  const auto world = secured_world(dir, certs, domain);
  ASSERT_TRUE(world->running());

  Seen plain_seen;
  ParticipantOptions plain_options;
  plain_options.domain_id = domain;
  plain_options.name = "security_test_plain";
  plain_options.on_endpoint = plain_seen.callback();
  const Participant plain(plain_options);
  Subscriber<msg::JointState> plain_states(plain, "teo/rightArm/state", Qos::sensor());
  Subscriber<msg::Image> plain_images(plain, "teo/camera/rgb", Qos::sensor());

  const Participant tool(secured(certs, "tool", domain));
  Subscriber<msg::JointState> tool_states(tool, "teo/rightArm/state", Qos::sensor());
  Subscriber<msg::Image> tool_images(tool, "teo/camera/rgb", Qos::sensor());
  ASSERT_TRUE(tool_states.wait_for_newer(0, 30s).has_value()) << read(dir / "world.log");
  ASSERT_TRUE(tool_images.wait_for_newer(0, 10s).has_value()) << read(dir / "world.log");
  // The world has been publishing for a while: 3 s more for the plain one.
  std::this_thread::sleep_for(3s);
  const auto listed = test::run(kEcho + " --list --duration 2 --domain " + std::to_string(domain), 20);
  EXPECT_EQ(plain_states.received(), 0u);
  EXPECT_EQ(plain_images.received(), 0u);
  EXPECT_EQ(plain_seen.robot_writers(), "") << "the unauthenticated participant discovered these";
  // cgda-echo, unauthenticated too, sees the plain participant's readers
  // (it is one of them), never a writer of the world's.
  for (const std::string topic : {"teo/rightArm/state", "teo/trunk/state", "teo/camera/rgb"})
    EXPECT_THAT(listed.output, Not(testing::ContainsRegex(topic + "\t[^\t]*\t[1-9][0-9]* writer"))) << listed.output;
  EXPECT_GT(tool_states.received(), 10u);
  EXPECT_EQ(world->stop(), 0) << read(dir / "world.log");
}

// A participant with a complete, self-signed set (its own CA, the host's
// permissions) is not authenticated: it reads nothing, and its commands
// never reach the world, whose arm stays where it was.
TEST(DdsSecurityLink, ACertificateFromAnUntrustedCaReadsAndMovesNothing) {
  const fs::path dir = scratch("rogue");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const int domain = test_domain::kSecurityRogue;
  const auto world = secured_world(dir, certs, domain);
  ASSERT_TRUE(world->running());
  const Participant tool(secured(certs, "tool", domain));
  Subscriber<msg::JointState> states(tool, "teo/rightArm/state", Qos::sensor());
  const auto first = states.wait_for_newer(0, 30s);
  ASSERT_TRUE(first.has_value()) << read(dir / "world.log");
  const std::vector<double> start = arm_of(first->data);
  ASSERT_EQ(start.size(), kArm.size());

  const Participant rogue(secured(certs / "rogue", "rogue", domain));
  Subscriber<msg::JointState> rogue_states(rogue, "teo/rightArm/state", Qos::sensor());
  Publisher<msg::JointCommand> rogue_commands(rogue, "teo/rightArm/command", Qos::command());
  std::vector<double> target = start;
  target[3] += 0.3;  // the elbow [rad], inside its limits from rest
  for (unsigned long long id = 1; id <= 30; ++id) {
    rogue_commands.write(arm_command(id, target));
    std::this_thread::sleep_for(100ms);
  }
  const auto now = states.latest();
  ASSERT_TRUE(now.has_value());
  EXPECT_EQ(rogue_commands.matched(), 0);
  EXPECT_EQ(rogue_states.received(), 0u);
  EXPECT_LT(max_difference(arm_of(now->data), start), 1e-9) << "the rogue's command moved the arm";
  EXPECT_EQ(now->data.command_id(), 0u);
  EXPECT_EQ(world->stop(), 0);
  EXPECT_THAT(read(dir / "world.log"), HasSubstr("0 commands accepted"));
}

// The read-only tool identity cannot make a command writer (its
// permissions say so, and DDS Security refuses it); the arm stays still.
// The host identity, on the same link, can: its command moves the arm (so
// the refusal is the permissions', not a broken link).
TEST(DdsSecurityLink, AReadOnlyToolCannotCommandTheArm) {
  const fs::path dir = scratch("tool");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const int domain = test_domain::kSecurityTool;
  const auto world = secured_world(dir, certs, domain);
  ASSERT_TRUE(world->running());
  const Participant tool(secured(certs, "tool", domain));
  Subscriber<msg::JointState> states(tool, "teo/rightArm/state", Qos::sensor());
  const auto first = states.wait_for_newer(0, 30s);
  ASSERT_TRUE(first.has_value()) << read(dir / "world.log");
  const std::vector<double> start = arm_of(first->data);
  ASSERT_EQ(start.size(), kArm.size());

  const std::string refused =
      error_of([&] { Publisher<msg::JointCommand> commands(tool, "teo/rightArm/command", Qos::command()); });
  EXPECT_THAT(refused, HasSubstr("could not create a writer")) << refused;
  std::this_thread::sleep_for(2s);
  const auto still = states.latest();
  ASSERT_TRUE(still.has_value());
  EXPECT_LT(max_difference(arm_of(still->data), start), 1e-9);
  EXPECT_EQ(still->data.command_id(), 0u);

  const Participant host(secured(certs, "host", domain));
  Publisher<msg::JointCommand> commands(host, "teo/rightArm/command", Qos::command());
  ASSERT_TRUE(commands.wait_for_matched(1, 20s));
  std::vector<double> target = start;
  target[3] += 0.3;
  ASSERT_TRUE(commands.write(arm_command(1, target)));
  bool arrived = false;
  for (auto deadline = Clock::now() + 20s; Clock::now() < deadline && !arrived; std::this_thread::sleep_for(20ms)) {
    const auto s = states.latest();
    arrived = s && s->data.command_id() == 1 && max_difference(arm_of(s->data), target) < 1e-6;
  }
  EXPECT_TRUE(arrived) << "the host's command did not move the arm";
  EXPECT_EQ(world->stop(), 0) << read(dir / "world.log");
}

// The e-stop on a secured link: mid-move, cgda-estop with the operator
// identity (allowed to write */estop and nothing else) stops the secured
// world's arm, which holds short of its target and refuses the host's next
// command; the read-only tool identity cannot even send it.
TEST(DdsSecurityLink, TheOperatorsEstopHoldsTheSecuredArmMidMove) {
  const fs::path dir = scratch("estop");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const int domain = test_domain::kSecurityEstop;
  const auto world = secured_world(dir, certs, domain);
  ASSERT_TRUE(world->running());
  const Participant host(secured(certs, "host", domain));
  Subscriber<msg::JointState> states(host, "teo/rightArm/state", Qos::sensor());
  Publisher<msg::JointCommand> commands(host, "teo/rightArm/command", Qos::command());
  const auto first = states.wait_for_newer(0, 30s);
  ASSERT_TRUE(first.has_value()) << read(dir / "world.log");
  ASSERT_TRUE(commands.wait_for_matched(1, 20s));
  const std::vector<double> start = arm_of(first->data);
  std::vector<double> target = start;
  target[3] += 0.8;  // the elbow, 0.8 rad at 0.1 rad/s: 8 s, time for two secured tools to join
  msg::JointCommand slow = arm_command(1, target);
  slow.max_velocity(0.1);
  ASSERT_TRUE(commands.write(slow));
  std::this_thread::sleep_for(500ms);

  const std::string estop = std::string(CGDA_ESTOP) + " -d " + std::to_string(domain) + " --security-dir " +
                            certs.string() + " --timeout 20";
  const auto refused = test::run(estop + " --identity tool --source tool 2>&1", 60);
  // The tool may write nothing: DDS Security refuses the writer itself.
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, AllOf(HasSubstr("topic not found in allow rule"),
                                    HasSubstr("'teo/estop': could not create a writer")));
  const auto engaged = test::run(estop + " --source operator 2>&1", 60);  // the operator identity by default
  ASSERT_EQ(engaged.exit_code, 0) << engaged.output << read(dir / "world.log");
  EXPECT_THAT(engaged.output, HasSubstr("teo/estop engaged"));

  // Braked to a stop (at most 0.1 rad/s, 20 rad/s^2: well within 0.5 s),
  // short of the target, and it stays there.
  std::this_thread::sleep_for(500ms);
  const auto held = states.latest();
  ASSERT_TRUE(held.has_value());
  std::this_thread::sleep_for(1s);
  const auto later = states.latest();
  ASSERT_TRUE(later.has_value());
  EXPECT_LT(max_difference(arm_of(later->data), arm_of(held->data)), 1e-9) << read(dir / "world.log");
  EXPECT_GT(std::abs(arm_of(later->data)[3] - target[3]), 0.2) << "the arm went on to its target";
  EXPECT_GT(std::abs(arm_of(later->data)[3] - start[3]), 0.03) << "the arm never moved";
  // Commands are refused while it is engaged.
  ASSERT_TRUE(commands.write(arm_command(2, target)));
  std::this_thread::sleep_for(1s);
  EXPECT_LT(max_difference(arm_of(states.latest()->data), arm_of(later->data)), 1e-9);
  EXPECT_EQ(world->stop(), 0);
  const std::string log = read(dir / "world.log");
  EXPECT_THAT(log, AllOf(HasSubstr("e-stop 'operator' from"), HasSubstr("the e-stop is engaged")));
  EXPECT_THAT(log, ::testing::Not(HasSubstr("e-stop 'tool' from")));
}

// The secured paint run: cgda-world (paint-world-secure.toml) and cgda-host
// (paint-teo-secure.toml) with the certificates of $CGDA_SECURITY_DIR; the
// run completes with every goal reached, the tool identity follows the
// summary, an unauthenticated cgda-echo sees none of it. Joint speeds as in
// world_test.cc (driver 2 rad/s, world 4 rad/s) keep the motion short.
TEST(DdsSecurityLink, TheSecuredPaintRunCompletes) {
  const fs::path dir = scratch("paint");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const std::string script =
      "cd " + dir.string() + " || exit 1; export CGDA_SECURITY_DIR=" + certs.string() + " CGDA_DOMAIN=" +
      std::to_string(test_domain::kSecurityPaint) + "; " + kWorld + " --config " +
      (kConfigs / "paint-world-secure.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!; " + kEcho +
      " cgda/summary --identity tool --count 1 --duration 80 > summary.jsonl 2> echo.log & s=$!; " + kEcho +
      " cgda/summary --count 1 --duration 30 > plain.jsonl 2> plain.log & p=$!; " + kHost + " --config " +
      (kConfigs / "paint-teo-secure.toml").string() +
      " --set robot.max_velocity=2 --report teo.json > host.log 2>&1; h=$?; wait $s; wait $p; e=$?; "
      "kill -TERM $w; wait $w; echo world exit $?; echo plain echo exit $e; echo host exit $h";
  const auto result = test::run(script, 120);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << world_log;
  const json teo = json::parse(read(dir / "teo.json"));
  std::cout << "secured paint run: " << teo.at("steps").size() << " motor executions, goals "
            << teo.at("goals_reached") << " of " << teo.at("n_goals") << "\n";
  // The host's verdict (paint.toml's 5 %): at least 10 of 13, as embedded.
  EXPECT_GE(teo.at("goals_reached").get<int>(), 10) << host_log;
  EXPECT_GT(teo.at("steps").size(), 0u);
  // The tool read the summary; the unauthenticated echo saw nothing (exit 1).
  const std::string summary = read(dir / "summary.jsonl");
  ASSERT_FALSE(summary.empty()) << read(dir / "echo.log");
  EXPECT_EQ(json::parse(summary).at("goals_reached"), teo.at("goals_reached"));
  EXPECT_THAT(result.output, HasSubstr("plain echo exit 1")) << read(dir / "plain.log");
  EXPECT_EQ(read(dir / "plain.jsonl"), "");
}

// DDS Security on one side only: the host's start-up timeout says what
// discovery saw instead of asking whether the robot side runs. A secured
// host against a plain world names the participant that failed
// authentication; a plain host against a secured world names the
// participants it saw, none of them writing the stream.
TEST(DdsSecurityLink, SecurityOnOneSideOnlyIsNamedAtTheStartUpTimeout) {
  const fs::path dir = scratch("one_side");
  const fs::path certs = make_certs(dir);
  if (rerun_in_namespace()) return;
  const std::string timeout = " --no-dds --quiet --set robot.startup_timeout_s=4";
  {
    const int domain = test_domain::kSecurityOneSidePlainWorld;
    Child world({kWorld, "--config", (kConfigs / "paint-world.toml").string(), "--set", "robot.progress_period_s=0"},
                {"CGDA_DOMAIN=" + std::to_string(domain)}, dir / "plain_world.log");
    ASSERT_TRUE(world.running());
    const auto host = test::run("CGDA_SECURITY_DIR=" + certs.string() + " CGDA_DOMAIN=" + std::to_string(domain) +
                                    " " + kHost + " --config " + (kConfigs / "paint-teo-secure.toml").string() +
                                    timeout,
                                60);
    std::cout << "secured host, plain world: " << host.output;
    EXPECT_NE(host.exit_code, 0) << host.output;
    EXPECT_THAT(host.output,
                AllOf(HasSubstr("no joint state on 'teo/trunk/state' within startup_timeout_s = 4 s: "),
                      testing::ContainsRegex("[1-9][0-9]* participant\\(s\\) on DDS domain " + std::to_string(domain) +
                                             " failed DDS Security authentication, "
                                             "the last: participant [0-9a-f.]+ failed"),
                      Not(HasSubstr("is the robot side running"))))
        << host.output;
    EXPECT_EQ(world.stop(), 0) << read(dir / "plain_world.log");
  }
  {
    const int domain = test_domain::kSecurityOneSideSecuredWorld;
    const auto world = secured_world(dir, certs, domain);
    ASSERT_TRUE(world->running());
    const auto host = test::run("CGDA_DOMAIN=" + std::to_string(domain) + " " + kHost + " --config " +
                                    (kConfigs / "paint-teo.toml").string() + timeout,
                                60);
    std::cout << "plain host, secured world: " << host.output;
    EXPECT_NE(host.exit_code, 0) << host.output;
    EXPECT_THAT(host.output,
                AllOf(HasSubstr("no joint state on 'teo/trunk/state' within startup_timeout_s = 4 s: "
                                "participants on DDS domain " + std::to_string(domain) + ": 'cgda_world'"),
                      HasSubstr("none writing it (DDS Security on one side only"),
                      Not(HasSubstr("is the robot side running"))))
        << host.output;
    EXPECT_EQ(world->stop(), 0) << read(dir / "world.log");
  }
}

// The tools' --identity without a folder, or with one that is not there: a
// usage error naming the option and the script.
TEST(DdsSecurityTools, EchoNamesAMissingSecurityFolder) {
  ::unsetenv("CGDA_SECURITY_DIR");
  const auto none = test::run(kEcho + " --list --identity tool --domain " +
                              std::to_string(test_domain::kSecurityConfig));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.output, AllOf(HasSubstr("--security-dir"), HasSubstr("CGDA_SECURITY_DIR")));
  const auto missing = test::run(kEcho + " --list --security-dir /nonexistent/certs --domain " +
                                 std::to_string(test_domain::kSecurityConfig));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, AllOf(HasSubstr("/nonexistent/certs"), HasSubstr("make-dds-security.sh")));
}

}  // namespace
}  // namespace cgda::dds
