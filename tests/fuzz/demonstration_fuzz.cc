// Fuzz target: the demonstration reader (framework/src/action_model_io.cc)
// and the generalization it feeds. The first line of an input is a source
// spec "GLOB:FIELDS" (its glob is replaced by the file), the rest the file.
#include <cmath>
#include <cstdint>
#include <string>

#include "cgda/action_model.h"
#include "cgda/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in = cgda::fuzz::as_text(data, size);
  const auto eol = in.find('\n');
  if (eol == std::string_view::npos) return 0;
  try {
    auto source = cgda::DemonstrationSource::parse(std::string(in.substr(0, eol)));
    source.glob = cgda::fuzz::write_file("demo.csv", in.substr(eol + 1)).string();
    const auto demos = cgda::read_demonstrations(source);
    // What cgda-generalize does next, with its smallest T_min.
    const int n = cgda::intermediate_goal_count(demos, 0.5);
    const Eigen::MatrixXd goals = cgda::generalize(demos, n);
    for (Eigen::Index k = 0; k < goals.size(); ++k)
      if (!std::isfinite(goals.data()[k])) __builtin_trap();  // finite samples, finite goals
  } catch (const cgda::Error&) {
  }
  return 0;
}
