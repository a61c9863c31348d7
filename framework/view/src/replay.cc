#include "replay.h"

#include <cmath>
#include <cstddef>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/error.h"
#include "cgda/input_file.h"
#include "cgda/intervention.h"
#include "scene_json.h"

namespace cgda::view {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& key, const std::string& what) {
  throw Error(fmt::format("{}: key '{}': {}", file.string(), key, what));
}

void require_numbers(const std::filesystem::path& file, const std::string& key, const json& v, bool finite = true) {
  if (!v.is_array()) bad(file, key, "expected an array of numbers");
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!v[k].is_number() || (finite && !std::isfinite(v[k].get<double>())))
      bad(file, fmt::format("{}[{}]", key, k), "expected a finite number");
}

std::string png_of(const Image& image) {
  if (image.width <= 0 || image.height <= 0) return {};
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", bgr, bytes);
  return {bytes.begin(), bytes.end()};
}

json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

json action_document(const Host& host, const std::vector<std::string>& joint_names, const Scene& start) {
  const ActionModel& model = host.model();
  json goals = json::array();
  for (int j = 0; j < model.n(); ++j) goals.push_back(vector_json(model.goal(j)));
  return {{"config", host.config().source()},
          {"action", host.action_name()},
          {"strategy", host.strategy_name()},
          {"feature_names", model.feature_names},
          {"units", host.units()},
          {"goals", std::move(goals)},
          {"tolerance", vector_json(host.tolerance())},
          {"joint_names", joint_names},
          {"camera", camera_json(start)},
          {"warnings", json::array()},
          {"steps", json::array()},
          {"frames", json::array()}};
}

json read_report(const std::filesystem::path& file) {
  const std::string text = read_input(file, "the run report", kMaxConfigBytes * 4);
  json r = json::parse(text, nullptr, false);
  if (r.is_discarded()) throw Error(fmt::format("{}: not a JSON document (a report of cgda-host --report)", file.string()));
  if (!r.is_object()) throw Error(fmt::format("{}: expected a JSON object (a report of cgda-host --report)", file.string()));
  for (const char* key : {"action", "strategy"})
    if (!r.contains(key) || !r[key].is_string()) bad(file, key, "expected a string");
  if (!r.contains("steps") || !r["steps"].is_array()) bad(file, "steps", "expected an array of steps");
  const json& steps = r["steps"];
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const json& s = steps[k];
    const std::string at = fmt::format("steps[{}]", k);
    if (!s.is_object()) bad(file, at, "expected an object");
    if (!s.contains("goal") || !s["goal"].is_number_integer() || s["goal"].get<long>() < 1)
      bad(file, at + ".goal", "expected a goal number (1 or more)");
    if (!s.contains("joints_rad")) bad(file, at + ".joints_rad", "missing");
    require_numbers(file, at + ".joints_rad", s["joints_rad"]);
    for (const char* key : {"features", "predicted"})
      if (s.contains(key)) require_numbers(file, at + "." + key, s[key]);
    for (const char* key : {"rit_s", "evaluations"})
      if (s.contains(key) && !(s[key].is_number() && std::isfinite(s[key].get<double>())))
        bad(file, at + "." + key, "expected a finite number");
  }
  return r;
}

Replay build_replay(const Host& host, const json& report, const std::string& report_name, const ReplayOptions& options) {
  require(options.frames_per_move >= 1, "frames_per_move must be at least 1");
  const std::string action = report["action"].get<std::string>();
  if (action != host.action_name())
    throw Error(fmt::format("{}: the report is of the action '{}', the config's action is '{}': replay it with the "
                            "config that made it (the report names it: '{}')",
                            report_name, action, host.action_name(), report.value("config", std::string("?"))));

  MentalExecution mind = host.mind();
  Simulator& sim = mind.simulator();
  // Report joints are in the gene map's order: find each in the simulator's.
  const std::vector<std::string>& report_joints = host.genes().joint_names();
  const std::vector<std::string>& sim_joints = sim.joint_names();
  std::vector<int> to_sim(report_joints.size(), -1);
  for (std::size_t k = 0; k < report_joints.size(); ++k)
    for (std::size_t i = 0; i < sim_joints.size(); ++i)
      if (sim_joints[i] == report_joints[k]) to_sim[k] = static_cast<int>(i);

  std::vector<Intervention> interventions;
  if (host.config().has("robot")) interventions = read_interventions(host.config().section("robot"));

  Replay replay;
  json steps = json::array(), frames = json::array();
  const SensorRequest camera_only{false, true, false};
  SensorData sensed;
  auto take = [&](const Simulator& state, int step, double t) {
    Scene scene = state.scene();
    json frame = frame_json(scene);
    frame["step"] = step, frame["t"] = t;
    std::string png;
    if (options.camera_images && scene.has_camera) {
      state.sense(camera_only, sensed);
      if (sensed.image) png = png_of(*sensed.image);
    }
    frame["camera_image"] = png.empty() ? json(nullptr) : json(fmt::format("/api/camera/{}.png", frames.size()));
    frames.push_back(std::move(frame));
    replay.camera_png.push_back(std::move(png));
    replay.scenes.push_back(std::move(scene));
  };

  take(sim, -1, 1.0);
  const json& report_steps = report["steps"];
  long previous_goal = 0;
  for (std::size_t k = 0; k < report_steps.size(); ++k) {
    const json& s = report_steps[k];
    const auto joints = s["joints_rad"].get<std::vector<double>>();
    if (joints.size() != report_joints.size())
      throw Error(fmt::format("{}: key 'steps[{}].joints_rad': expected {} joints (the config's: {}), found {}",
                              report_name, k, report_joints.size(), fmt::join(report_joints, ", "), joints.size()));
    std::vector<double> target = sim.joint_positions();
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (to_sim[j] >= 0) target[static_cast<std::size_t>(to_sim[j])] = joints[j];

    // The mind's chosen move as a ghost: its target pose.
    const auto ghost = sim.clone();
    ghost->move(target);

    // Frames along the move from scratch copies (a move follows the
    // straight joint-space path), then the move itself in one piece, as the
    // run made it, for the frame at its end.
    const std::vector<double> from = sim.joint_positions();
    std::vector<double> part(from.size());
    for (int f = 1; f < options.frames_per_move; ++f) {
      const double t = static_cast<double>(f) / options.frames_per_move;
      for (std::size_t j = 0; j < from.size(); ++j) part[j] = from[j] + t * (target[j] - from[j]);
      const auto partway = sim.clone();
      partway->move(part);
      take(*partway, static_cast<int>(k), t);
    }
    sim.move(target);
    for (Intervention& i : interventions)
      if (i.after_step && *i.after_step == static_cast<int>(k) + 1) sim.intervene(i.what, i.params);
    take(sim, static_cast<int>(k), 1.0);

    const long goal = s["goal"].get<long>();
    json step{{"goal", goal},
              {"retry", goal == previous_goal},
              {"target", target},
              {"ghost", links_json(ghost->scene())},
              {"features", s.value("features", json::array())},
              {"predicted", s.value("predicted", json::array())},
              {"rit_s", s.value("rit_s", 0.0)},
              {"evaluations", s.value("evaluations", 0L)}};
    steps.push_back(std::move(step));
    previous_goal = goal;
  }
  for (const Intervention& i : interventions)
    if (i.at_time_s)
      replay.warnings.push_back(fmt::format("{}: an intervention at a time ('at_time_s') is not replayed: a replay "
                                            "has no clock; its moves are shown without it",
                                            i.where));

  replay.document = action_document(host, sim_joints, replay.scenes.front());
  replay.document["report"] = report_name;
  replay.document["strategy"] = report["strategy"];
  replay.document["seed"] = report.value("seed", json(nullptr));
  replay.document["complete"] = report.value("complete", json(nullptr));
  if (replay.document["feature_names"].empty()) replay.document["feature_names"] = report.value("feature_names", json::array());
  replay.document["warnings"] = replay.warnings;
  replay.document["steps"] = std::move(steps);
  replay.document["frames"] = std::move(frames);
  return replay;
}

}  // namespace cgda::view
