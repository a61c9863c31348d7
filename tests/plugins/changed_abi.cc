// Feature plugin "changedabi": an ordinary plugin, built (tests/plugins/
// CMakeLists.txt) against a copy of cgda's interface headers with one header
// changed, as a plugin built against another cgda would be. The loader must
// refuse it and say to rebuild it.
#include <cstdlib>

#include "cgda/feature.h"

namespace cgda::test {
namespace {

class ChangedAbi final : public Feature {
 public:
  explicit ChangedAbi(const Config&) { std::abort(); }  // never reached: the record is checked first
  static PluginDescription describe() { return {"Built against changed headers (test-only)", {}, {}}; }
  std::vector<std::string> names() const override { return {"changed"}; }
  void extract(const SensorData&, std::span<double>, WorldEstimate&) const override {}
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Feature, cgda::test::ChangedAbi, "changedabi", "0.0.1")
