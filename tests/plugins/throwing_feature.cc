// Feature plugin "throwing": its constructor always throws, so that the host
// can check the message survives the library being unloaded.
#include "cgda/error.h"
#include "cgda/feature.h"

namespace cgda::test {
namespace {

class ThrowingFeature final : public Feature {
 public:
  explicit ThrowingFeature(const Config& config) {
    throw Error(config.where("reason") + ": deliberate failure in the throwing plugin");
  }
  static PluginDescription describe() {
    return {"Its constructor always throws (test-only)",
            {{"reason", "string", "", "", "never read: the constructor throws first", false}},
            {}};
  }
  std::vector<std::string> names() const override { return {}; }
  void extract(const SensorData&, std::span<double>, WorldEstimate&) const override {}
};

}  // namespace
}  // namespace cgda::test

CGDA_PLUGIN(Feature, cgda::test::ThrowingFeature, "throwing", "0.0.1")
