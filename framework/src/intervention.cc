#include "cgda/intervention.h"

namespace cgda {

std::vector<Intervention> read_interventions(const Config& config) {
  std::vector<Intervention> out;
  if (!config.has("interventions")) return out;
  for (const auto& t : config.get_tables("interventions")) {
    Intervention iv;
    iv.where = t.where();
    iv.what = t.get_string("what");
    if (iv.what.empty()) t.fail("what", "expected the name of an intervention, found an empty string");
    const bool by_step = t.has("after_step"), by_time = t.has("at_time_s");
    if (by_step == by_time)
      t.fail(by_step ? "at_time_s" : "",
             by_step ? "expected either after_step or at_time_s, found both"
                     : "expected after_step = k (after the k-th motor execution) or at_time_s = t, found neither");
    if (by_step) iv.after_step = t.get_int_as<int>("after_step", 1, 1, 1000000);
    if (by_time) iv.at_time_s = t.get_number("at_time_s", 0.0, 0.0, 1e9);
    iv.params = t;
    out.push_back(std::move(iv));
  }
  return out;
}

}  // namespace cgda
