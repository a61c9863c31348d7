// cgda-view: a replay shows what the run did (its painted cells move by
// move, its tool point), the server answers only its own page, and the page,
// drawn by headless Chromium, shows what the report says and puts the wall
// where the world's camera sees it.
#include <sys/wait.h>

#include <cmath>
#include <string>
#include <thread>
#include <utility>  // before Boost.Asio 1.74, which uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/host.h"
#include "replay.h"
#include "server.h"
#include "snapshot.h"
#include "test_files.h"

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
}

}  // namespace
