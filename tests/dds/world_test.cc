// The whole DDS path, end to end, with the real binaries and configs:
// cgda-world serves the Simbody world on TEO's topics, cgda-host drives it
// through the teo driver (configs/paint-teo.toml), cgda-echo follows the run
// from outside, cgda-record turns the robot's streams into a demonstration
// that cgda-generalize reads. Each case runs in a network namespace of its
// own when the machine allows it (only `lo`, no multicast: nothing can leak
// and parallel cases cannot hear each other), else on the host's loopback,
// and each on its own DDS domain.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "domain_ids.h"
#include "process_helpers.h"

namespace cgda::dds {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;

const std::string kWorld = CGDA_WORLD;
const std::string kHost = CGDA_HOST;
const std::string kEcho = CGDA_ECHO;
const std::string kRecord = CGDA_RECORD;
const std::string kGeneralize = CGDA_GENERALIZE;
const fs::path kConfigs = fs::path(CGDA_SOURCE_DIR) / "configs";

// A scratch folder per test case.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CGDA_BINARY_DIR) / "tests" / "dds" / "world_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

// A world config in the scratch folder (absolute paths into configs/): the
// simbody `world`, TEO's two body parts, and `extra` TOML after them.
void write_world(const fs::path& file, const std::string& world, const std::string& robot_keys,
                 const std::string& extra) {
  write(file, "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                  "\"\nworld = \"" + (kConfigs / "worlds" / world).string() + "\"\n\n[robot]\n" + robot_keys +
                  "\n[[robot.parts]]\nname = \"trunk\"\njoints = [\"waist_yaw\", \"waist_pitch\"]\n\n"
                  "[[robot.parts]]\nname = \"rightArm\"\njoints = [\"r_shoulder_pitch\", \"r_shoulder_roll\", "
                  "\"r_shoulder_yaw\", \"r_elbow_pitch\", \"r_wrist_yaw\", \"r_wrist_pitch\"]\n\n" +
                  extra);
}

// Runs a shell script on DDS domain `domain`, inside a private network
// namespace when possible; bounded by `timeout_s`.
test::Run run_script(const fs::path& dir, int domain, const std::string& body, int timeout_s) {
  const bool isolated = test::why_no_network_namespace().empty();
  const fs::path script = dir / "run.sh";
  write(script, std::string(isolated ? "ip link set lo up\n" : "") + "export CGDA_DOMAIN=" + std::to_string(domain) +
                    "\ncd " + dir.string() + "\n" + body + "\n");
  std::cout << (isolated ? "[ in a private network namespace ]\n" : "[ on the host's loopback ]\n");
  return test::run(std::string(isolated ? "unshare -n " : "") + "sh " + script.string(), timeout_s);
}

// The rates of cgda-world's final line: "... N joint states a part (R Hz), M images (R Hz) ...".
struct WorldRates {
  double states_hz = 0, images_hz = 0, wrenches_hz = 0;
  int motor_executions = -1;
};

WorldRates world_rates(const std::string& log) {
  WorldRates r;
  std::smatch m;
  const std::regex stopped(
      R"(stopped after [0-9.]+ s: [0-9]+ joint states a part \(([0-9.]+) Hz\), [0-9]+ images \(([0-9.]+) Hz\), )"
      R"([0-9]+ wrenches \(([0-9.]+) Hz\); [0-9]+ commands accepted, [0-9]+ refused; ([0-9]+) motor executions)");
  if (std::regex_search(log, m, stopped)) {
    r.states_hz = std::stod(m[1]);
    r.images_hz = std::stod(m[2]);
    r.wrenches_hz = std::stod(m[3]);
    r.motor_executions = std::stoi(m[4]);
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// A feature's final value, by name, from a report's or summary's
// "final_features" list of {name, value, goal}.
double final_value(const json& j, const std::string& name) {
  for (const auto& f : j.at("final_features"))
    if (f.at("name") == name) return f.at("value").get<double>();
  ADD_FAILURE() << "no final feature '" << name << "' in " << j.at("final_features").dump();
  return 0;
}

// The host's painted % over DDS against the embedded default, the run
// followed with cgda-echo from outside; the world stops cleanly on SIGTERM.
TEST(CgdaWorld, PaintOverDdsPaintsAsMuchAsTheEmbeddedDefaultAndIsFollowedWithEcho) {
  const fs::path dir = scratch("paint");
  // Joint speeds (driver 2 rad/s, world 4 rad/s) keep the motion short in CI.
  const std::string script =
      kHost + " --config " + (kConfigs / "paint.toml").string() +
      " --no-dds --quiet --report embedded.json || exit 11\n" +
      kWorld + " --config " + (kConfigs / "paint-world.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" +
      kEcho + " cgda/progress --count 30 --timeout 50 > progress.jsonl 2> echo.log & p=$!\n" +
      kEcho + " cgda/summary --count 1 --timeout 50 > summary.jsonl 2>> echo.log & s=$!\n" +
      kEcho + " cgda/action_model --count 1 --timeout 50 > model.jsonl 2>> echo.log & m=$!\n" +
      kHost + " --config " + (kConfigs / "paint-teo.toml").string() +
      " --set robot.max_velocity=2 --report teo.json > host.log 2>&1; h=$?\n" +
      "wait $s; wait $m; sleep 1; kill $p 2>/dev/null; wait $p\n"
      "kill -TERM $w; wait $w; echo \"world exit $?\"\n"
      "echo \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldPaint, script, 55);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(result.output, HasSubstr("world exit 0")) << result.output << world_log;

  const json embedded = json::parse(read(dir / "embedded.json"));
  const json teo = json::parse(read(dir / "teo.json"));
  const double painted_embedded = final_value(embedded, "painted_percent");
  const double painted_dds = final_value(teo, "painted_percent");
  std::vector<double> rit;
  for (const auto& r : teo.at("rit_s")) rit.push_back(r.get<double>());
  const WorldRates rates = world_rates(world_log);
  std::cout << "painted over DDS " << painted_dds << " %, embedded " << painted_embedded << " %; "
            << teo.at("steps").size() << " motor executions; median RIT " << median(rit) * 1e3 << " ms; world "
            << rates.states_hz << " joint states/s a part, " << rates.images_hz << " images/s\n";
  // The same strategy, seed and world; perception over DDS (a camera frame
  // of its own noise) may steer OET a little differently.
  EXPECT_GE(painted_dds, 80.0) << host_log;
  EXPECT_NEAR(painted_dds, painted_embedded, 10.0) << host_log;
  EXPECT_EQ(teo.at("strategy"), "oet");

  // The stream rates (>= 100 joint states/s, >= 10 images/s by design) are
  // printed above, not asserted: a loaded CI machine must not fail a timing.
  EXPECT_GT(rates.states_hz, 0.0) << world_log;
  EXPECT_GT(rates.images_hz, 0.0) << world_log;
  EXPECT_EQ(rates.motor_executions, static_cast<int>(teo.at("steps").size())) << world_log;

  // cgda-echo saw the run: one progress sample per motor execution, in
  // order, the summary and the action model.
  const auto progress = lines_of(read(dir / "progress.jsonl"));
  ASSERT_EQ(progress.size(), teo.at("steps").size()) << read(dir / "echo.log");
  for (std::size_t i = 0; i < progress.size(); ++i) {
    const json p = json::parse(progress[i]);
    EXPECT_EQ(p.at("step").get<int>(), static_cast<int>(i) + 1);
    EXPECT_EQ(p.at("strategy"), "oet");
    EXPECT_EQ(p.at("feature_names")[0], "painted_percent");
    EXPECT_DOUBLE_EQ(p.at("features")[0].get<double>(),
                     teo.at("steps")[i].at("features")[0].get<double>());
  }
  const auto summary = lines_of(read(dir / "summary.jsonl"));
  ASSERT_EQ(summary.size(), 1u) << read(dir / "echo.log");
  const json s = json::parse(summary[0]);
  EXPECT_DOUBLE_EQ(final_value(s, "painted_percent"), painted_dds);
  EXPECT_EQ(s.at("evaluations").get<long>(), teo.at("evaluations").get<long>());
  const auto model = lines_of(read(dir / "model.jsonl"));
  ASSERT_EQ(model.size(), 1u);
  EXPECT_EQ(json::parse(model[0]).at("n").get<int>(), 13);  // the paper's n for paint
}

// Iron over DDS: the JR3 wrench and the arm's joints come from cgda-world,
// the strategy is iron.toml's (iron-teo.toml extends it). It presses and
// ends at the final goal like the embedded run.
TEST(CgdaWorld, IronOverDdsPressesAndReachesTheFinalGoal) {
  const fs::path dir = scratch("iron");
  const std::string script =
      kHost + " --config " + (kConfigs / "iron.toml").string() + " --no-dds --quiet --report embedded.json || exit 11\n" +
      kWorld + " --config " + (kConfigs / "iron-world.toml").string() +
      " --set robot.max_velocity=4 --set robot.progress_period_s=0 > world.log 2>&1 & w=$!\n" + kHost +
      " --config " + (kConfigs / "iron-teo.toml").string() +
      " --set robot.max_velocity=2 --no-dds --report teo.json > host.log 2>&1; h=$?\n"
      "kill -TERM $w; wait $w\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldIron, script, 50);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  const json teo = json::parse(read(dir / "teo.json"));
  const json embedded = json::parse(read(dir / "embedded.json"));
  double fz_min = 1e9;
  for (const auto& s : teo.at("steps")) fz_min = std::min(fz_min, s.at("features")[3].get<double>());
  std::cout << "iron over DDS: " << teo.at("steps").size() << " motor executions, lowest Fz " << fz_min
            << " N, discrepancy " << teo.at("discrepancy") << " (embedded " << embedded.at("discrepancy") << ")\n";
  EXPECT_EQ(teo.at("goals_reached"), 9) << host_log;
  EXPECT_LE(fz_min, -15.0) << host_log;  // in contact, pressing (the goal: -30 N)
  // The embedded run and this one agree until the first contact (the world
  // moves in ticks, the simulated robot in sub-steps; contact is path-
  // dependent): the first three moves are the same.
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(teo.at("steps")[i].at("joints_rad"), embedded.at("steps")[i].at("joints_rad")) << "move " << i;
}

// A person paints the whole wall once the second move is over: the host
// perceives it (through the camera image over DDS) and OET, localizing at
// the final goal, stops early.
TEST(CgdaWorld, AnInterventionInTheWorldMidRunIsPerceivedByTheHost) {
  const fs::path dir = scratch("intervention");
  std::string all_cells;
  for (int c = 0; c < 64; ++c) all_cells += (c ? ", " : "") + std::to_string(c);
  write_world(dir / "world.toml", "paint.toml", "max_velocity = 4.0\nprogress_period_s = 0\n",
              "[[interventions]]\nafter_step = 2\nwhat = \"paint_cells\"\ncells = [" + all_cells + "]\n");
  const std::string script = kWorld + " --config world.toml > world.log 2>&1 & w=$!\n" + kHost + " --config " +
                             (kConfigs / "paint-teo.toml").string() +
                             " --set robot.max_velocity=2 --no-dds --report teo.json > host.log 2>&1; h=$?\n"
                             "kill -TERM $w; wait $w\necho \"host exit $h\"\n";
  const auto result = run_script(dir, test_domain::kWorldIntervention, script, 50);
  const std::string host_log = read(dir / "host.log"), world_log = read(dir / "world.log");
  ASSERT_THAT(result.output, HasSubstr("host exit 0")) << result.output << host_log << world_log;
  EXPECT_THAT(world_log, HasSubstr("intervention \"paint_cells\" after motor execution 2")) << world_log;

  const json steps = json::parse(read(dir / "teo.json")).at("steps");
  ASSERT_GE(steps.size(), 3u) << host_log;
  std::vector<double> painted;
  for (const auto& s : steps) painted.push_back(s.at("features")[0].get<double>());
  std::cout << "painted % perceived after each move:";
  for (double p : painted) std::cout << " " << p;
  std::cout << "\n";
  // Before: what two moves of the brush paint. The world applies it when the
  // next move starts, so the host perceives it after its third move.
  EXPECT_LT(painted[0], 40.0) << host_log;
  EXPECT_LT(painted[1], 50.0) << host_log;
  EXPECT_GE(painted[2], 95.0) << host_log;
  // Adapted: perceived at the final goal, OET has nothing left to do there
  // and stops long before its 30 moves.
  EXPECT_LT(steps.size(), 10u) << host_log;
}

// A demonstration recorded from the robot's streams (the arm pushed by a
// person half-way) becomes an action model with cgda-generalize.
TEST(CgdaWorld, ARecordedDemonstrationGeneralizes) {
  const fs::path dir = scratch("record");
  write_world(dir / "world.toml", "iron.toml", "progress_period_s = 0\n",
              "[[interventions]]\nat_time_s = 3.0\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\n"
              "delta_deg = 40.0\n");
  const std::string script =
      kWorld + " --config world.toml --duration 12 > world.log 2>&1 & w=$!\n" + kRecord + " --features " +
      (kConfigs / "iron-teo.toml").string() + " --rate 10 --duration 4 --out demo.csv 2> record.log || exit 12\n" +
      kRecord + " --topic teo/jr3/wrench --count 5 --out wrench.csv 2>> record.log || exit 13\n" + kRecord +
      " --topic teo/rightArm/state --count 3 --rate 20 --out arm.csv 2>> record.log || exit 14\n" +
      "kill -TERM $w; wait $w\n" + kGeneralize +
      " --tmin 1 --names ee_x,ee_y,ee_z,fz --out model.txt \"demo.csv:2,3,4,5\" 2> generalize.log || exit 15\n"
      "echo done\n";
  const auto result = run_script(dir, test_domain::kWorldRecord, script, 40);
  ASSERT_THAT(result.output, HasSubstr("done")) << result.output << read(dir / "world.log") << read(dir / "record.log")
                                                << read(dir / "generalize.log");
  EXPECT_THAT(read(dir / "record.log"), HasSubstr("columns: id time ee_x ee_y ee_z fz"));

  // SPEC §1: id, timestamp [s], the values; ids and times increase.
  const auto demo = lines_of(read(dir / "demo.csv"));
  ASSERT_GE(demo.size(), 30u);  // 4 s at 10 Hz
  double previous_t = 0;
  for (const auto& line : demo) {
    std::istringstream in(line);
    std::vector<double> f;
    for (double v; in >> v;) f.push_back(v);
    ASSERT_EQ(f.size(), 6u) << line;
    EXPECT_GT(f[1], previous_t) << line;
    EXPECT_GT(f[1], 1.6e9) << line;  // wall-clock stamps, like the icra2018 files
    previous_t = f[1];
  }

  // The model: n = floor(ceil(4 s) / 1 s) = 4 goals of 4 features; the push
  // moved the end-effector between the first goal and the last.
  std::vector<std::vector<double>> goals;
  for (const auto& line : lines_of(read(dir / "model.txt"))) {
    if (line[0] == '#') continue;
    std::istringstream in(line);
    std::vector<double> row;
    for (double v; in >> v;) row.push_back(v);
    goals.push_back(row);
  }
  ASSERT_EQ(goals.size(), 4u) << read(dir / "model.txt");
  ASSERT_EQ(goals.front().size(), 4u);
  const double moved = std::hypot(goals.back()[0] - goals.front()[0], goals.back()[1] - goals.front()[1],
                                  goals.back()[2] - goals.front()[2]);
  EXPECT_GT(moved, 0.05) << read(dir / "model.txt");

  // --topic: the wrench as the jr3 files have it (Fx Fy Fz Tx Ty Tz), joint positions of a part.
  const auto wrench = lines_of(read(dir / "wrench.csv"));
  ASSERT_EQ(wrench.size(), 5u);
  for (const auto& line : wrench) {
    std::istringstream in(line);
    int fields = 0;
    for (double v; in >> v;) ++fields;
    EXPECT_EQ(fields, 8) << line;
  }
  const auto arm = lines_of(read(dir / "arm.csv"));
  ASSERT_EQ(arm.size(), 3u);
  std::istringstream first(arm[0]);
  int fields = 0;
  for (double v; first >> v;) ++fields;
  EXPECT_EQ(fields, 8) << arm[0];  // id, time, six right-arm joints
}

TEST(CgdaWorld, ConfigErrorsNameTheFileAndTheKey) {
  const fs::path dir = scratch("errors");
  const std::string config = (kConfigs / "paint-world.toml").string();
  auto typo = test::run(kWorld + " --config " + config + " --set robot.max_velocty=3 --duration 1", 20);
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_THAT(typo.output, HasSubstr("max_velocty")) << typo.output;
  EXPECT_THAT(typo.output, HasSubstr("unknown key")) << typo.output;

  write_world(dir / "bad.toml", "paint.toml", "", "[[interventions]]\nafter_step = 1\nwhat = \"paint_cell\"\ncells = [1]\n");
  auto bad = test::run(kWorld + " --config " + (dir / "bad.toml").string() + " --duration 1", 20);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("bad.toml")) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("unknown intervention 'paint_cell'")) << bad.output;

  write(dir / "joint.toml", "[simulator]\nplugin = \"simbody\"\nmodel = \"" + (kConfigs / "teo/teo.urdf").string() +
                                "\"\nworld = \"" + (kConfigs / "worlds/paint.toml").string() +
                                "\"\n[robot]\n[[robot.parts]]\nname = \"rightArm\"\njoints = [\"r_elbow\"]\n");
  auto joint = test::run(kWorld + " --config " + (dir / "joint.toml").string() + " --duration 1", 20);
  EXPECT_EQ(joint.exit_code, 2) << joint.output;
  EXPECT_THAT(joint.output, HasSubstr("joint 'r_elbow' is not a joint of the world")) << joint.output;

  auto help = test::run(kWorld + " --help", 10);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--duration"));
}

}  // namespace
}  // namespace cgda::dds
