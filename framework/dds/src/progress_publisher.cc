#include "cgda/dds/progress_publisher.h"

#include <algorithm>
#include <cmath>

#include "cgda/dds/json.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"

namespace cgda::dds {

namespace {

void require_finite(double v, const std::string& what) {
  require(std::isfinite(v), "progress publisher: " + what + " must be a finite number, found " + std::to_string(v));
}

}  // namespace

struct ProgressPublisher::Impl {
  Impl(const Participant& participant)
      : model_writer(participant, std::string(topics::kActionModel), topics::qos_for(topics::kActionModel)),
        progress_writer(participant, std::string(topics::kProgress), topics::qos_for(topics::kProgress)),
        summary_writer(participant, std::string(topics::kSummary), topics::qos_for(topics::kSummary)),
        ros2_progress_writer(participant, std::string(topics::kRos2Progress), topics::qos_for(topics::kRos2Progress)),
        ros2_summary_writer(participant, std::string(topics::kRos2Summary), topics::qos_for(topics::kRos2Summary)),
        target_writer(participant, std::string(topics::kTarget), topics::qos_for(topics::kTarget)) {}

  // The sample's JSON line (cgda-echo's) as a std_msgs/String, for ROS 2 tools.
  template <class T>
  void write_json(Publisher<ros2_msg::String>& writer, const T& sample, std::string_view topic) {
    ros2_msg::String line;
    line.data(nlohmann::json(sample).dump());
    require(writer.write(line), "progress publisher: DDS refused the sample on '" + std::string(topic) + "'");
  }

  Publisher<msg::ActionModel> model_writer;
  Publisher<msg::ExecutionProgress> progress_writer;
  Publisher<msg::RunSummary> summary_writer;
  Publisher<ros2_msg::String> ros2_progress_writer;
  Publisher<ros2_msg::String> ros2_summary_writer;
  Publisher<msg::MoveTarget> target_writer;
  std::string action;
  std::string strategy;
  std::vector<std::string> feature_names;
  int n_goals = 0;
  int steps = 0;
  long evaluations = 0;
};

ProgressPublisher::ProgressPublisher(const Participant& participant, std::string action, std::string strategy,
                                     const ActionModel& model, const Eigen::VectorXd& scales)
    : impl_(std::make_unique<Impl>(participant)) {
  require(scales.size() == 0 || scales.size() == model.m(),
          "progress publisher: expected " + std::to_string(model.m()) + " feature scales (one per feature), found " +
              std::to_string(scales.size()));
  impl_->action = std::move(action);
  impl_->strategy = std::move(strategy);
  impl_->n_goals = model.n();
  impl_->feature_names = model.feature_names;
  impl_->feature_names.resize(static_cast<std::size_t>(model.m()));

  msg::ActionModel sample;
  sample.stamp(now_stamp());
  sample.action(impl_->action);
  sample.feature_names(impl_->feature_names);
  std::vector<double> s(static_cast<std::size_t>(model.m()), 1.0);
  for (int i = 0; i < scales.size(); ++i) {
    require_finite(scales[i], "scale " + std::to_string(i));
    s[static_cast<std::size_t>(i)] = scales[i];
  }
  sample.scales(s);
  sample.n(model.n());
  sample.m(model.m());
  std::vector<double> goals;
  goals.reserve(static_cast<std::size_t>(model.n() * model.m()));
  for (int j = 0; j < model.n(); ++j) {
    for (int i = 0; i < model.m(); ++i) {
      require_finite(model.goals(j, i), "goal " + std::to_string(j) + " feature " + std::to_string(i));
      goals.push_back(model.goals(j, i));  // row-major: goal j, feature i at j * m + i
    }
  }
  sample.goals(std::move(goals));
  require(impl_->model_writer.write(sample), "progress publisher: DDS refused the action model sample on '" +
                                                 std::string(topics::kActionModel) + "'");
}

ProgressPublisher::~ProgressPublisher() = default;

void ProgressPublisher::publish_target(std::uint32_t move, const Move& target,
                                       const std::vector<std::string>& joint_names) {
  require(target.joints_rad.size() == joint_names.size(),
          "progress publisher: expected " + std::to_string(joint_names.size()) + " joint targets, found " +
              std::to_string(target.joints_rad.size()));
  for (std::size_t i = 0; i < joint_names.size(); ++i) require_finite(target.joints_rad[i], "target of " + joint_names[i]);
  msg::MoveTarget t;
  t.stamp(now_stamp());
  t.move(move);
  t.goal(target.goal + 1);
  t.names(joint_names);
  t.positions(target.joints_rad);
  require(impl_->target_writer.write(t), "progress publisher: DDS refused the sample on 'cgda/target'");
}

void ProgressPublisher::publish_step(const StepRecord& step) {
  const auto m = static_cast<long>(impl_->feature_names.size());
  require(step.features.size() == m, "progress publisher: expected " + std::to_string(m) +
                                         " perceived features (the action model's), found " +
                                         std::to_string(step.features.size()));
  require(step.move.evaluations >= 0,
          "progress publisher: evaluations of a step must be >= 0, found " + std::to_string(step.move.evaluations));
  require_finite(step.move.fitness, "fitness");
  require_finite(step.rit_s, "rit_s");
  for (long i = 0; i < m; ++i) require_finite(step.features[i], "feature '" + impl_->feature_names[i] + "'");

  impl_->steps += 1;
  impl_->evaluations += step.move.evaluations;
  msg::ExecutionProgress sample;
  sample.stamp(now_stamp());
  sample.action(impl_->action);
  sample.strategy(impl_->strategy);
  sample.step(static_cast<uint32_t>(impl_->steps));
  sample.goal(step.move.goal + 1);  // 1..n, as the console and the report number goals
  sample.n_goals(impl_->n_goals);
  sample.evaluations(impl_->evaluations);
  sample.step_evaluations(step.move.evaluations);
  sample.fitness(step.move.fitness);
  sample.rit_s(step.rit_s);
  sample.feature_names(impl_->feature_names);
  sample.features(std::vector<double>(step.features.data(), step.features.data() + m));
  // The world against the mind (no NaN on the wire: a non-finite one is left out).
  if (step.divergence.size() == m && step.divergence.allFinite())
    sample.divergence(std::vector<double>(step.divergence.data(), step.divergence.data() + m));
  require(impl_->progress_writer.write(sample), "progress publisher: DDS refused the progress sample on '" +
                                                    std::string(topics::kProgress) + "'");
  impl_->write_json(impl_->ros2_progress_writer, sample, topics::kRos2Progress);
}

void ProgressPublisher::publish_summary(const RunSummaryRecord& summary) {
  require_finite(summary.fitness, "summary fitness");
  require_finite(summary.discrepancy, "summary discrepancy");
  require_finite(summary.mean_rit_s, "summary mean RIT");
  require_finite(summary.median_rit_s, "summary median RIT");
  const auto& names = impl_->feature_names;
  require(summary.final_features.empty() || summary.final_features.size() == names.size(),
          "progress publisher: expected the summary's final features to be the action model's " +
              std::to_string(names.size()) + " or none, found " + std::to_string(summary.final_features.size()));
  std::vector<msg::FinalFeature> final_features;
  for (std::size_t i = 0; i < summary.final_features.size(); ++i) {
    const FinalFeature& f = summary.final_features[i];
    require(f.name == names[i], "progress publisher: summary final feature " + std::to_string(i) + " is '" + f.name +
                                    "'; expected the action model's '" + names[i] + "'");
    require_finite(f.value, "summary final value of '" + f.name + "'");
    require_finite(f.goal, "summary final goal of '" + f.name + "'");
    msg::FinalFeature out;
    out.name(f.name);
    out.value(f.value);
    out.goal(f.goal);
    final_features.push_back(std::move(out));
  }
  msg::RunSummary sample;
  sample.stamp(now_stamp());
  sample.action(impl_->action);
  sample.strategy(impl_->strategy);
  sample.evaluations(summary.evaluations);
  sample.fitness(summary.fitness);
  sample.discrepancy(summary.discrepancy);
  sample.goals_reached(summary.goals_reached);
  sample.n_goals(impl_->n_goals);
  sample.final_features(std::move(final_features));
  sample.mean_rit_s(summary.mean_rit_s);
  sample.median_rit_s(summary.median_rit_s);
  sample.complete(summary.complete);
  sample.error(summary.error);
  require(impl_->summary_writer.write(sample), "progress publisher: DDS refused the summary sample on '" +
                                                   std::string(topics::kSummary) + "'");
  impl_->write_json(impl_->ros2_summary_writer, sample, topics::kRos2Summary);
}

bool ProgressPublisher::flush(std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] { return std::max(std::chrono::duration<double>(0), std::chrono::duration<double>(deadline - std::chrono::steady_clock::now())); };
  const bool model = impl_->model_writer.wait_for_acknowledgments(left());
  const bool progress = impl_->progress_writer.wait_for_acknowledgments(left());
  const bool summary = impl_->summary_writer.wait_for_acknowledgments(left());
  const bool ros2_progress = impl_->ros2_progress_writer.wait_for_acknowledgments(left());
  const bool ros2_summary = impl_->ros2_summary_writer.wait_for_acknowledgments(left());
  return model && progress && summary && ros2_progress && ros2_summary;
}

int ProgressPublisher::steps() const { return impl_->steps; }
long ProgressPublisher::evaluations() const { return impl_->evaluations; }

}  // namespace cgda::dds
