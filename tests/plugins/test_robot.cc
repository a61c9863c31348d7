// Robot plugin "testrobot": an ideal robot of the toy world (goes exactly
// where told); `fail_after` makes motor execution fail, for the host's
// run-failure path; `move_s` makes each motor execution take that long, so
// that a test can stop a run in its middle.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "cgda/robot.h"
#include "toy_world.h"

namespace cgda::test {
namespace {

class TestRobot final : public Robot {
 public:
  explicit TestRobot(const Config& config)
      : joints_(config.has("joints") ? config.get_strings("joints")
                                     : std::vector<std::string>{"j1", "j2", "j3"}),
        fail_after_(config.get_int("fail_after", -1, -1, 1000000)),
        die_after_(config.get_int("die_after", -1, -1, 1000000)),
        die_in_rank_(config.get_int("die_in_rank", -1, -1, 1000000)),
        move_s_(config.get_number("move_s", 0.0, 0.0, 60.0)) {
    position_.assign(joints_.size(), 0.0);
  }
  static PluginDescription describe() {
    return {"An ideal robot of the toy world (test-only)",
            {{"joints", "strings", "", "", "its joints (default [\"j1\", \"j2\", \"j3\"])", false},
             {"fail_after", "integer", "-1", "", "motor execution fails after this many moves (-1: never)", false},
             {"move_s", "number", "0", "0 to 60", "seconds each motor execution takes", false},
             {"die_after", "integer", "-1", "",
              "the process aborts after this many moves (-1: never): a process that dies", false},
             {"die_in_rank", "integer", "-1", "",
              "die_after only in the MPI rank OMPI_COMM_WORLD_RANK names (-1: in every process)", false}},
            {}};
  }
  const std::vector<std::string>& joint_names() const override { return joints_; }
  void execute(std::span<const double> target, std::uint32_t /*move*/) override {
    require(target.size() == joints_.size(),
            fmt::format("testrobot: expected {} joint targets, found {}", joints_.size(), target.size()));
    if (die_after_ >= 0 && moves_ >= die_after_) {
      const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
      if (die_in_rank_ < 0 || (rank != nullptr && std::atoi(rank) == die_in_rank_)) std::abort();
    }
    if (fail_after_ >= 0 && moves_ >= fail_after_)
      throw Error(fmt::format("testrobot: motor execution {} failed (fail_after = {})", moves_ + 1, fail_after_));
    for (std::size_t i = 0; i < target.size(); ++i) {
      require(std::isfinite(target[i]), "testrobot: non-finite joint target");
      position_[i] = target[i];
    }
    if (move_s_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(move_s_));
    ++moves_;
  }
  SensorData perceive() override {
    SensorData s;
    s.time_s = static_cast<double>(moves_);
    s.joint_names = joints_;
    s.joint_positions = position_;
    return s;
  }

 private:
  std::vector<std::string> joints_;
  std::int64_t fail_after_;
  std::int64_t die_after_;
  std::int64_t die_in_rank_;
  double move_s_;
  std::int64_t moves_ = 0;
  std::vector<double> position_;
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Robot, cgda::test::TestRobot, "testrobot", "0.1.0")
