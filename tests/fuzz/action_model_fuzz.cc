// Fuzz target: the action model reader (framework/src/action_model_io.cc).
// A model read is written and read again: the two must be equal.
#include <cstdint>
#include <sstream>

#include "cgda/action_model.h"
#include "cgda/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cgda::fuzz::write_file("model.txt", cgda::fuzz::as_text(data, size));
  cgda::ActionModel model;
  try {
    model = cgda::read_action_model(file);
  } catch (const cgda::Error&) {
    return 0;
  }
  std::ostringstream text;
  cgda::write_action_model(model, text);
  const auto again = cgda::read_action_model(cgda::fuzz::write_file("again.txt", text.str()));
  if (again.goals.rows() != model.goals.rows() || again.goals.cols() != model.goals.cols() ||
      again.feature_names != model.feature_names || !(again.goals.array() == model.goals.array()).all())
    __builtin_trap();  // write -> read is exact (cgda/action_model.h)
  return 0;
}
