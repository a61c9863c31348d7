// cgda-view: a replay shows what the run did (its painted cells move by
// move, its tool point), the server answers only its own page, and the page,
// drawn by headless Chromium, shows what the report says and puts the wall
// where the world's camera sees it.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <set>

#include <cmath>
#include <string>
#include <thread>
#include <utility>  // before Boost.Asio 1.74, which uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/dds/participant.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/security.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/dds/types.h"
#include "cgda/host.h"
#include "replay.h"
#include "server.h"
#include "snapshot.h"
#include "test_files.h"

extern char** environ;

namespace {

using nlohmann::json;
const std::string kSource = CGDA_SOURCE_DIR;

json run_report(const std::string& config) {
  cgda::Host host = cgda::Host::from_config(kSource + "/configs/" + config);
  return json::parse(cgda::to_json(host.run()));
}

int cells_on(const json& frame) {
  int n = 0;
  for (const json& o : frame["objects"])
    for (const json& s : o["shapes"])
      if (s["kind"] == "cells")
        for (char c : s["on"].get<std::string>()) n += c == '1';
  return n;
}

TEST(ViewReplay, PaintedCellsFollowTheReportMoveByMove) {
  const json report = run_report("paint.toml");
  const cgda::Host host = cgda::Host::from_config(kSource + "/configs/paint.toml");
  const cgda::view::Replay replay = cgda::view::build_replay(host, report, "run.json", {4, true});
  const json& doc = replay.document;
  const std::size_t steps = report["steps"].size();
  ASSERT_GT(steps, 5u);
  ASSERT_EQ(doc["frames"].size(), 1 + 4 * steps);
  EXPECT_EQ(cells_on(doc["frames"][0]), 0);
  for (const json& f : doc["frames"]) {
    if (f["t"] != 1.0 || f["step"] == -1) continue;
    const json& step = report["steps"][f["step"].get<std::size_t>()];
    // painted_percent = painted cells / 64 * 100 (docs/algorithms.md §6).
    EXPECT_DOUBLE_EQ(cells_on(f) * 100.0 / 64, step["features"][0].get<double>()) << "step " << f["step"];
    EXPECT_FALSE(replay.camera_png[&f - &doc["frames"][0]].empty());
  }
  // Every move's ghost is where the move ends.
  for (std::size_t k = 0; k < steps; ++k)
    EXPECT_EQ(doc["steps"][k]["ghost"], doc["frames"][4 * (k + 1)]["links"]) << "step " << k;
  // Halfway along a move, the joints are halfway.
  const auto a = doc["frames"][4]["joints"].get<std::vector<double>>(), m = doc["frames"][6]["joints"].get<std::vector<double>>(),
             b = doc["frames"][8]["joints"].get<std::vector<double>>();
  for (std::size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(m[j], (a[j] + b[j]) / 2, 1e-12);
  EXPECT_EQ(doc["camera"]["width"], 320);
}

TEST(ViewReplay, TheToolPointIsWhereTheIronRunPutIt) {
  const json report = run_report("iron.toml");
  const cgda::Host host = cgda::Host::from_config(kSource + "/configs/iron.toml");
  const cgda::view::Replay replay = cgda::view::build_replay(host, report, "run.json", {2, false});
  const auto names = report["feature_names"].get<std::vector<std::string>>();
  ASSERT_EQ(names[0], "ee_x");
  for (const json& f : replay.document["frames"]) {
    if (f["t"] != 1.0 || f["step"] == -1) continue;
    const json& predicted = report["steps"][f["step"].get<std::size_t>()]["predicted"];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f["tool"][k].get<double>(), predicted[k].get<double>(), 1e-9);
  }
  const auto png = cgda::view::snapshot_png(replay, {320, 240, -1});
  const cv::Mat image = cv::imdecode(png, cv::IMREAD_COLOR);
  EXPECT_EQ(image.cols, 320);
  EXPECT_EQ(image.rows, 240);
}

TEST(ViewReplay, ReportsOfAnotherActionOrBrokenOnesAreRefusedByName) {
  const cgda::Host host = cgda::Host::from_config(kSource + "/configs/paint.toml");
  const json iron = run_report("iron.toml");
  const std::string other = cgda::test::error_of([&] { cgda::view::build_replay(host, iron, "iron.json"); });
  EXPECT_NE(other.find("iron.json: the report is of the action 'iron', the config's action is 'paint'"), std::string::npos)
      << other;
  cgda::test::TempDir dir;
  const auto nan = dir.write("nan.json", R"({"action":"paint","strategy":"oet","steps":[{"goal":1,"joints_rad":[0,"x"]}]})");
  const std::string bad = cgda::test::error_of([&] { cgda::view::read_report(nan); });
  EXPECT_NE(bad.find("nan.json: key 'steps[0].joints_rad[1]': expected a finite number"), std::string::npos) << bad;
  const auto not_json = dir.write("broken.json", "{\"action\":");
  EXPECT_NE(cgda::test::error_of([&] { cgda::view::read_report(not_json); }).find("broken.json: not a JSON document"),
            std::string::npos);
  const auto wrong = dir.write("short.json", R"({"action":"paint","strategy":"oet","steps":[{"goal":1,"joints_rad":[0]}]})");
  const std::string count = cgda::test::error_of([&] { cgda::view::build_replay(host, cgda::view::read_report(wrong), "short.json"); });
  EXPECT_NE(count.find("short.json: key 'steps[0].joints_rad': expected 8 joints"), std::string::npos) << count;
}

// One GET to the server; returns the status.
int get(std::uint16_t port, const std::string& target, const std::string& host, const std::string& origin = {}) {
  namespace http = boost::beast::http;
  boost::asio::io_context io;
  boost::asio::ip::tcp::socket socket(io);
  socket.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, host);
  if (!origin.empty()) req.set(http::field::origin, origin);
  req.keep_alive(false);
  http::write(socket, req);
  boost::beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(socket, buffer, res);
  return static_cast<int>(res.result_int());
}

TEST(ViewServer, AnswersOnlyItsOwnHostAndOriginAndOnlyFilesUnderItsRoots) {
  cgda::test::TempDir dir;
  dir.write("web/index.html", "<html></html>");
  dir.write("secret.txt", "no");
  cgda::view::ServerOptions options;
  options.port = 0;
  options.web_root = dir.path() / "web";
  options.three_root = "/usr/share/javascript/three";
  cgda::view::Server server(options, [](const std::string& name) -> std::optional<cgda::view::Response> {
    if (name == "session") return cgda::view::Response{200, "application/json", "{}"};
    return std::nullopt;
  });
  std::thread serving([&] { server.run(); });
  const std::uint16_t p = server.port();
  const std::string self = fmt::format("127.0.0.1:{}", p);
  EXPECT_EQ(get(p, "/", self), 200);
  EXPECT_EQ(get(p, "/api/session", fmt::format("localhost:{}", p)), 200);
  EXPECT_EQ(get(p, "/api/session", self, fmt::format("http://127.0.0.1:{}", p)), 200);
  EXPECT_EQ(get(p, "/api/nothing", self), 404);
  EXPECT_EQ(get(p, "/api/session", fmt::format("rebound.example:{}", p)), 403);  // DNS rebinding
  EXPECT_EQ(get(p, "/api/session", self, "http://other.example"), 403);         // another site's page
  EXPECT_EQ(get(p, "/../secret.txt", self), 404);
  EXPECT_EQ(get(p, "/%2e%2e/secret.txt", self), 404);
  server.stop();
  serving.join();
}

bool can_unshare_the_network() { return std::system("unshare -n true >/dev/null 2>&1") == 0; }
bool has_chromium() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

// Runs cgda-view on `report` and Chromium against `url_tail`, alone in a
// network namespace of their own (only lo), with `chromium_args`.
cgda::test::CommandResult page(const cgda::test::TempDir& dir, const std::filesystem::path& report,
                               const std::string& url_tail, const std::string& chromium_args) {
  const std::string script = fmt::format(
      "ip link set lo up\n"
      "{bin}/bin/cgda-view --config {src}/configs/paint.toml --report {report} --port 18400 >{dir}/view.out 2>&1 &\n"
      "pid=$!\n"
      "for i in $(seq 200); do grep -q serving {dir}/view.out && break; sleep 0.05; done\n"
      "timeout -k 5 60 chromium --headless=new --no-sandbox --use-gl=angle --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --hide-scrollbars --virtual-time-budget=5000 {args} "
      "'http://127.0.0.1:18400/{tail}' 2>/dev/null\n"
      "kill $pid\n",
      fmt::arg("bin", CGDA_BINARY_DIR), fmt::arg("src", kSource), fmt::arg("report", report.string()),
      fmt::arg("dir", dir.path().string()), fmt::arg("args", chromium_args), fmt::arg("tail", url_tail));
  const auto file = dir.write("page.sh", script);
  return cgda::test::run_command("timeout -k 5 90 unshare -n sh " + file.string(), dir.path());
}

TEST(ViewPage, ChromiumDrawsTheReplayThatTheReportRecords) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  if (!has_chromium()) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  cgda::test::TempDir dir;
  const json report = run_report("paint.toml");
  const auto file = dir.write("run.json", report.dump());
  const auto r = page(dir, file, "?frame=last", "--dump-dom");
  const auto at = r.out.find("<pre id=\"cgda-state\"");
  ASSERT_NE(at, std::string::npos) << r.out << cgda::test::read_file(dir.path() / "view.out");
  const auto open = r.out.find('>', at) + 1, close = r.out.find("</pre>", open);
  const json state = json::parse(r.out.substr(open, close - open));
  ASSERT_EQ(state["ready"], true) << state;
  const json& last = report["steps"].back();
  // What the page drew, against the report and the model (TEO's right arm:
  // 5 segments between joint origins along the chain, and the brush).
  EXPECT_EQ(state["frames"], 1 + 8 * report["steps"].size());
  EXPECT_EQ(state["links"], 5);
  EXPECT_EQ(state["objects"], 1);
  EXPECT_EQ(state["goal"], last["goal"]);
  EXPECT_EQ(state["n_goals"], report["n_goals"]);
  EXPECT_EQ(state["cells"], 64);
  EXPECT_DOUBLE_EQ(state["cells_on"].get<int>() * 100.0 / 64, last["features"][0].get<double>());
}

TEST(ViewPage, TheCameraViewPutsTheWallWhereTheWorldCameraSeesIt) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  if (!has_chromium()) GTEST_SKIP() << "chromium is not installed (scripts/install-deps.sh installs it)";
  cgda::test::TempDir dir;
  const json report = run_report("paint.toml");
  const auto file = dir.write("run.json", report.dump());
  const std::string shot = (dir.path() / "shot.png").string();
  page(dir, file, "?frame=0&view=camera&bare=1", "--window-size=320,240 --screenshot=" + shot);
  const cv::Mat page_image = cv::imread(shot, cv::IMREAD_COLOR);
  ASSERT_FALSE(page_image.empty()) << cgda::test::read_file(dir.path() / "view.out");
  // The world camera's own frame (the simulator's ray caster, not three.js).
  const cgda::Host host = cgda::Host::from_config(kSource + "/configs/paint.toml");
  const cgda::view::Replay replay = cgda::view::build_replay(host, report, "run.json");
  const std::vector<std::uint8_t> png(replay.camera_png[0].begin(), replay.camera_png[0].end());
  const cv::Mat camera_image = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(camera_image.size(), cv::Size(320, 240));
  ASSERT_EQ(page_image.size(), cv::Size(320, 240));
  // The wall is the bright part of both, the rest dark background; the
  // camera draws dark lines between the cells, which a closing fills.
  auto wall = [](const cv::Mat& image) {
    cv::Mat grey, mask;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, mask, 110, 255, cv::THRESH_BINARY);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
    return mask;
  };
  const cv::Mat in_page = wall(page_image), in_camera = wall(camera_image);
  const int both = cv::countNonZero(in_page & in_camera), either = cv::countNonZero(in_page | in_camera);
  ASSERT_GT(either, 320 * 240 / 5);  // the wall fills much of the frame
  std::cout << "wall pixels in both: " << both << " of " << either << "\n";
  EXPECT_GT(static_cast<double>(both) / either, 0.9) << both << " of " << either;

  // The arm, where the camera's own projection puts it (its pose and
  // intrinsics, computed here, not by three.js): at the end of the move
  // that brings most link midpoints into view, each such midpoint is drawn
  // in the robot's blue-grey (the wall is white, grey or red, the
  // background dark).
  const json& doc = replay.document;
  const json& cam = doc["camera"];
  Eigen::Matrix4d pose;
  for (int k = 0; k < 16; ++k) pose.data()[k] = cam["pose"][static_cast<std::size_t>(k)].get<double>();
  const Eigen::Isometry3d root_to_camera = Eigen::Isometry3d(pose).inverse();
  const double fx = cam["fx"], cx = cam["cx"], cy = cam["cy"];
  auto project = [&](const json& a, const json& b, cv::Point& px) {
    const Eigen::Vector3d mid = (Eigen::Vector3d(a[0], a[1], a[2]) + Eigen::Vector3d(b[0], b[1], b[2])) / 2;
    const Eigen::Vector3d c = root_to_camera * mid;
    if (!(c.z() > 0.05)) return false;
    px = cv::Point(static_cast<int>(std::lround(cx + fx * c.x() / c.z() - 0.5)),
                   static_cast<int>(std::lround(cy + fx * c.y() / c.z() - 0.5)));
    return px.x >= 3 && px.x < 317 && px.y >= 3 && px.y < 237;
  };
  std::size_t best = 0, best_in_view = 0;
  for (std::size_t f = 0; f < doc["frames"].size(); ++f) {
    std::size_t in_view = 0;
    for (const json& l : doc["frames"][f]["links"]) {
      cv::Point px;
      in_view += project(l["a"], l["b"], px);
    }
    if (in_view > best_in_view) best = f, best_in_view = in_view;
  }
  ASSERT_GE(best_in_view, 2u) << "no frame shows the arm to the camera";
  const std::string arm_shot = (dir.path() / "arm.png").string();
  page(dir, file, fmt::format("?frame={}&view=camera&bare=1", best), "--window-size=320,240 --screenshot=" + arm_shot);
  const cv::Mat arm_image = cv::imread(arm_shot, cv::IMREAD_COLOR);
  ASSERT_EQ(arm_image.size(), cv::Size(320, 240));
  std::size_t drawn = 0;
  for (const json& l : doc["frames"][best]["links"]) {
    cv::Point px;
    if (!project(l["a"], l["b"], px)) continue;
    bool robot = false;  // blue-grey within two pixels of the projected midpoint
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const auto p = arm_image.at<cv::Vec3b>(px.y + dy, px.x + dx);  // BGR
        robot = robot || (p[0] > 90 && p[0] >= p[2] + 12);
      }
    drawn += robot;
    EXPECT_TRUE(robot) << "link " << l["name"] << " at pixel " << px.x << "," << px.y << " of frame " << best;
  }
  std::cout << "arm: " << drawn << " of " << best_in_view << " link midpoints in view drawn in the robot's colour, frame "
            << best << "\n";
}

// A child with stdout and stderr in `log`.
pid_t spawn_logged(const std::vector<std::string>& args, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// The exit status of `pid` within `seconds`, or -1 (then it is killed).
int wait_exit(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

// Chromium's DevTools protocol over its WebSocket: what the page's
// #cgda-state says now.
class DevTools {
 public:
  explicit DevTools(int port) : ws_(io_) {
    std::string target;
    for (int attempt = 0; attempt < 200 && target.empty(); ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      try {
        namespace http = boost::beast::http;
        boost::asio::ip::tcp::socket socket(io_);
        socket.connect({boost::asio::ip::make_address("127.0.0.1"), static_cast<std::uint16_t>(port)});
        http::request<http::empty_body> req{http::verb::get, "/json/list", 11};
        req.set(http::field::host, fmt::format("127.0.0.1:{}", port));
        http::write(socket, req);
        boost::beast::flat_buffer buffer;
        http::response<http::string_body> res;
        http::read(socket, buffer, res);
        for (const json& t : json::parse(res.body()))
          if (t["type"] == "page" && t["url"].get<std::string>().find("/api") == std::string::npos) {
            const std::string url = t["webSocketDebuggerUrl"];
            target = url.substr(url.find("/devtools/"));
          }
      } catch (const std::exception&) {
        // not up yet
      }
    }
    if (target.empty()) throw std::runtime_error("no Chromium page on the DevTools port");
    ws_.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), static_cast<std::uint16_t>(port)});
    ws_.handshake(fmt::format("127.0.0.1:{}", port), target);
  }
  json state() {
    const int id = ++id_;
    ws_.write(boost::asio::buffer(json{{"id", id},
                                       {"method", "Runtime.evaluate"},
                                       {"params",
                                        {{"expression", "document.getElementById('cgda-state').textContent"},
                                         {"returnByValue", true}}}}
                                      .dump()));
    for (;;) {
      boost::beast::flat_buffer buffer;
      ws_.read(buffer);
      const json reply = json::parse(boost::beast::buffers_to_string(buffer.data()));
      if (reply.value("id", 0) != id) continue;
      return json::parse(reply["result"]["result"].value("value", std::string("{}")), nullptr, false);
    }
  }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_;
  int id_ = 0;
};

constexpr int kLiveDomain = 181;
constexpr int kLivePort = 18401;

// Inside the namespace: cgda-world, cgda-view --live and a paint run over
// DDS; this process reads the page's stream (the WebSocket the page reads)
// and the joint states on DDS, and compares them.
// The robot side and the run: cgda's own topics (teo), or ROS 2's (the
// world playing a ros2_control robot, the host's `ros2` robot).
struct LiveRun {
  std::string world_config, run_config;
  std::vector<std::string> viewer_flags;
  bool ros2 = false;
  bool page = true;
  bool secure = false;  // DDS Security: files made by make-dds-security.sh, the test reads as `tool`
};

void live_case(const LiveRun& run) {
  cgda::test::TempDir dir;
  const std::string bin = std::string(CGDA_BINARY_DIR) + "/bin/", configs = kSource + "/configs/";
  const std::string domain = std::to_string(kLiveDomain);
  const auto certs = dir.path() / "certs";
  if (run.secure) {
    const auto made = cgda::test::run_command(kSource + "/scripts/make-dds-security.sh " + certs.string(), dir.path());
    ASSERT_EQ(made.status, 0) << made.out << made.err;
    ::setenv("CGDA_SECURITY_DIR", certs.c_str(), 1);  // for the children, as the configs ask
  }
  const pid_t world = spawn_logged({bin + "cgda-world", "--config", configs + run.world_config, "--domain", domain},
                                   dir.path() / "world.log");
  std::vector<std::string> viewer_args = {bin + "cgda-view", "--live", "--config", configs + run.run_config,
                                          "--domain", domain, "--port", std::to_string(kLivePort)};
  viewer_args.insert(viewer_args.end(), run.viewer_flags.begin(), run.viewer_flags.end());
  const pid_t viewer = spawn_logged(viewer_args, dir.path() / "view.log");
  ASSERT_GT(world, 0);
  ASSERT_GT(viewer, 0);
  for (int i = 0; i < 400 && cgda::test::read_file(dir.path() / "view.log").find("serving") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_NE(cgda::test::read_file(dir.path() / "view.log").find("serving"), std::string::npos)
      << cgda::test::read_file(dir.path() / "view.log");
  if (run.secure) {  // the read-only identity, not the config's (the host's, which may command the arm)
    EXPECT_NE(cgda::test::read_file(dir.path() / "view.log").find("as the security identity 'tool'"), std::string::npos)
        << cgda::test::read_file(dir.path() / "view.log");
  }

  // The joint states on DDS, as this process receives them.
  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  const std::vector<std::string> arm_joints = {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                                               "r_elbow_pitch",    "r_wrist_yaw",     "r_wrist_pitch"};
  // The arm's pose in a sample that names its joints (cgda's part, or ROS 2's every joint).
  auto arm_pose_of = [&](const std::vector<std::string>& names, const std::vector<double>& values) {
    std::vector<double> pose;
    for (const auto& j : arm_joints) {
      const auto at = std::find(names.begin(), names.end(), j);
      if (at == names.end() || static_cast<std::size_t>(at - names.begin()) >= values.size()) return std::vector<double>{};
      pose.push_back(values[static_cast<std::size_t>(at - names.begin())]);
    }
    return pose;
  };
  std::vector<std::pair<Clock::time_point, std::vector<double>>> states;
  cgda::dds::ParticipantOptions options;
  options.domain_id = kLiveDomain;
  if (run.secure) options.security = cgda::dds::SecurityFiles::in_folder(certs, "tool");
  cgda::dds::Participant participant(options);
  std::unique_ptr<cgda::dds::Subscriber<cgda::msg::JointState>> arm;
  std::unique_ptr<cgda::dds::Subscriber<cgda::dds::ros2_msg::JointState>> ros2_arm;
  if (run.ros2)
    ros2_arm = std::make_unique<cgda::dds::Subscriber<cgda::dds::ros2_msg::JointState>>(
        participant, "rt/joint_states", cgda::dds::ros2::sensor_data_qos(),
        [&](const cgda::dds::Received<cgda::dds::ros2_msg::JointState>& s) {
          std::lock_guard lock(mutex);
          states.emplace_back(s.arrival, arm_pose_of(s.data.name(), s.data.position()));
        });
  else
    arm = std::make_unique<cgda::dds::Subscriber<cgda::msg::JointState>>(
        participant, cgda::dds::topics::joint_state("teo", "rightArm"), cgda::dds::Qos::sensor(),
        [&](const cgda::dds::Received<cgda::msg::JointState>& s) {
          std::lock_guard lock(mutex);
          states.emplace_back(s.arrival, arm_pose_of(s.data.names(), s.data.positions()));
        });

  // The page's stream.
  namespace websocket = boost::beast::websocket;
  boost::asio::io_context io;
  websocket::stream<boost::asio::ip::tcp::socket> ws(io);
  ws.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), kLivePort});
  ws.handshake(fmt::format("127.0.0.1:{}", kLivePort), "/api/live");
  std::vector<std::pair<Clock::time_point, json>> messages;
  std::atomic<bool> reading{true};
  std::thread reader([&] {
    boost::beast::flat_buffer buffer;
    boost::beast::error_code ec;
    while (reading) {
      buffer.clear();
      ws.read(buffer, ec);
      if (ec) return;
      const auto now = Clock::now();
      std::lock_guard lock(mutex);
      messages.emplace_back(now, json::parse(boost::beast::buffers_to_string(buffer.data())));
    }
  });

  // The page itself, in headless Chromium, polled every 20 ms.
  std::vector<std::pair<Clock::time_point, json>> page_states;
  pid_t browser = -1;
  std::unique_ptr<DevTools> devtools;
  if (run.page && has_chromium()) {
    browser = spawn_logged({"/usr/bin/chromium", "--headless=new", "--no-sandbox", "--use-gl=angle",
                            "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--remote-debugging-port=18402",
                            "--user-data-dir=" + (dir.path() / "chromium").string(), "--window-size=1280,800",
                            fmt::format("http://127.0.0.1:{}/", kLivePort)},
                           dir.path() / "chromium.log");
    devtools = std::make_unique<DevTools>(18402);
  }
  std::atomic<bool> polling{devtools != nullptr};
  std::thread poller([&] {
    while (polling) {
      json state;
      try {
        state = devtools->state();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "DevTools: " << e.what();
        return;
      }
      {
        std::lock_guard lock(mutex);
        page_states.emplace_back(Clock::now(), std::move(state));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });

  const auto report_file = dir.path() / "run.json";
  const pid_t host = spawn_logged({bin + "cgda-host", "--config", configs + run.run_config, "--domain", domain,
                                   "--report", report_file.string(), "--quiet"},
                                  dir.path() / "host.log");
  const int host_exit = wait_exit(host, 120);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // the last frames
  polling = false;
  poller.join();
  if (browser > 0) {
    kill(browser, SIGTERM);
    wait_exit(browser, 20);
  }
  reading = false;
  boost::beast::error_code ignored;
  ws.next_layer().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
  reader.join();
  kill(viewer, SIGTERM);
  kill(world, SIGTERM);
  EXPECT_EQ(wait_exit(viewer, 20), 128 + SIGTERM) << cgda::test::read_file(dir.path() / "view.log");
  wait_exit(world, 20);
  ASSERT_EQ(host_exit, 0) << cgda::test::read_file(dir.path() / "host.log");
  const json report = json::parse(cgda::test::read_file(report_file));

  std::lock_guard lock(mutex);
  ASSERT_FALSE(messages.empty());
  const json& doc = messages.front().second;
  EXPECT_EQ(doc["action"], "paint");
  EXPECT_EQ(doc["goals"].size(), 13u);
  std::vector<json> steps, frames;
  std::vector<Clock::time_point> frame_arrivals;
  for (std::size_t k = 1; k < messages.size(); ++k) {
    if (messages[k].second.contains("step")) steps.push_back(messages[k].second["step"]);
    if (messages[k].second.contains("frame")) {
      frames.push_back(messages[k].second["frame"]);
      frame_arrivals.push_back(messages[k].first);
    }
  }
  // Every motor execution, as the report has it.
  ASSERT_EQ(steps.size(), report["steps"].size());
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k]["goal"], report["steps"][k]["goal"]) << "step " << k;
    EXPECT_EQ(steps[k]["features"], report["steps"][k]["features"]) << "step " << k;
  }
  // The world's state: the last frame's wall is the run's final one.
  ASSERT_GT(frames.size(), 10u);
  EXPECT_DOUBLE_EQ(cells_on(frames.back()) * 100.0 / 64, report["steps"].back()["features"][0].get<double>());
  // The mind's chosen move was shown while a move was under way, and is gone once the last was perceived.
  EXPECT_TRUE(std::any_of(frames.begin(), frames.end(), [](const json& f) { return f["ghost"].is_array(); }));
  EXPECT_TRUE(frames.back()["ghost"].is_null());

  // The arm moved in the page as on DDS: every frame's arm joints are a
  // state that was on DDS before it; how long after, measured.
  const auto names = doc["joint_names"].get<std::vector<std::string>>();
  // Timed from the pose's first state on DDS to the first frame that shows
  // it (later frames of a still arm show an old pose).
  std::vector<double> delays_ms, previous;
  std::set<std::vector<double>> poses;
  std::size_t new_poses = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto joints = frames[f]["joints"].get<std::vector<double>>();
    std::vector<double> arm_pose;
    for (const auto& j : arm_joints)
      arm_pose.push_back(joints[static_cast<std::size_t>(std::find(names.begin(), names.end(), j) - names.begin())]);
    poses.insert(arm_pose);
    if (arm_pose == previous) continue;
    previous = arm_pose;
    ++new_poses;
    for (const auto& [arrival, positions] : states)
      if (positions == arm_pose) {
        delays_ms.push_back(std::chrono::duration<double, std::milli>(frame_arrivals[f] - arrival).count());
        break;
      }
  }
  EXPECT_GT(poses.size(), 20u) << "the arm hardly moved in the stream";

  // The page: it drew the arm moving, with poses that were on DDS, and the
  // goals advancing to the run's last.
  if (devtools) {
    std::vector<double> page_delays_ms, last_page;
    std::size_t page_poses = 0;
    int most_steps = 0;
    json last_state;
    for (const auto& [when, state] : page_states) {
      if (!state.is_object() || state.value("ready", false) != true) continue;
      last_state = state;
      most_steps = std::max(most_steps, state.value("steps", 0));
      std::vector<double> arm_pose;
      const auto joints = state["joints"].get<std::vector<double>>();
      if (joints.size() != names.size()) continue;
      for (const auto& j : arm_joints)
        arm_pose.push_back(joints[static_cast<std::size_t>(std::find(names.begin(), names.end(), j) - names.begin())]);
      if (arm_pose == last_page) continue;
      last_page = arm_pose;
      ++page_poses;
      for (const auto& [arrival, positions] : states)
        if (positions == arm_pose) {
          page_delays_ms.push_back(std::chrono::duration<double, std::milli>(when - arrival).count());
          break;
        }
    }
    EXPECT_EQ(last_state.value("mode", std::string()), "live") << last_state;
    EXPECT_EQ(most_steps, static_cast<int>(report["steps"].size())) << last_state;
    EXPECT_EQ(last_state["goal"], report["steps"].back()["goal"]) << last_state;
    EXPECT_EQ(last_state["links"], 5);
    EXPECT_GT(page_poses, 10u) << "the arm hardly moved in the page";
    EXPECT_GT(page_delays_ms.size(), page_poses * 8 / 10) << "page poses that were never on DDS";
    std::sort(page_delays_ms.begin(), page_delays_ms.end());
    if (!page_delays_ms.empty())
      std::cout << fmt::format("page: {} polls, {} new poses; DDS state to the page's state (polled every 20 ms): "
                               "median {:.1f} ms, 95th {:.1f} ms, max {:.1f} ms\n",
                               page_states.size(), page_poses, page_delays_ms[page_delays_ms.size() / 2],
                               page_delays_ms[page_delays_ms.size() * 95 / 100], page_delays_ms.back());
  } else {
    std::cout << (run.page ? "page: chromium is not installed; the page was not tried\n" : "");
  }
  EXPECT_GT(delays_ms.size(), new_poses * 8 / 10) << "frames whose arm pose was never on DDS";
  std::sort(delays_ms.begin(), delays_ms.end());
  if (!delays_ms.empty())
    std::cout << fmt::format("live: {} frames ({} new poses), {} states; DDS state to frame: median {:.1f} ms, 95th "
                             "{:.1f} ms, max {:.1f} ms\n",
                             frames.size(), new_poses, states.size(), delays_ms[delays_ms.size() / 2],
                             delays_ms[delays_ms.size() * 95 / 100], delays_ms.back());
}

// Runs `name` again in a network namespace of its own, where it calls
// live_case() (CGDA_VIEW_IN_NAMESPACE set).
void in_namespace(const std::string& name) {
  if (!can_unshare_the_network()) GTEST_SKIP() << "unshare -n is not permitted here";
  cgda::test::TempDir dir;
  const auto r = cgda::test::run_command(
      "CGDA_VIEW_IN_NAMESPACE=1 timeout -k 5 180 unshare -n sh -c 'ip link set lo up; exec " +
          std::filesystem::read_symlink("/proc/self/exe").string() + " --gtest_filter=" + name + "'",
      dir.path());
  std::cout << r.out;
  EXPECT_EQ(r.status, 0) << r.out << r.err;
}

bool inside() { return std::getenv("CGDA_VIEW_IN_NAMESPACE") != nullptr; }

TEST(ViewLive, FollowsAPaintRunOverDdsInANetworkNamespaceOfItsOwn) {
  if (inside()) return live_case({"paint-world.toml", "paint-teo.toml", {}, false, true});
  in_namespace("ViewLive.FollowsAPaintRunOverDdsInANetworkNamespaceOfItsOwn");
}

// A ros2_control robot: the joints on rt/joint_states (cgda-world plays the
// robot on ROS 2's topics, and publishes its drawable state on teo/world).
TEST(ViewLive, FollowsAPaintRunOnRos2TopicsInANetworkNamespaceOfItsOwn) {
  if (inside()) return live_case({"paint-world-ros2.toml", "paint-ros2.toml", {"--world-topic", "teo/world"}, true, false});
  in_namespace("ViewLive.FollowsAPaintRunOnRos2TopicsInANetworkNamespaceOfItsOwn");
}

// Under DDS Security: the secured world and run, the viewer on the
// config's security folder with the read-only tool identity.
TEST(ViewLive, FollowsASecuredPaintRunAsTheReadOnlyToolInANetworkNamespaceOfItsOwn) {
  if (inside())
    return live_case({"paint-world-secure.toml", "paint-teo-secure.toml", {}, false, false, true});
  in_namespace("ViewLive.FollowsASecuredPaintRunAsTheReadOnlyToolInANetworkNamespaceOfItsOwn");
}

}  // namespace
