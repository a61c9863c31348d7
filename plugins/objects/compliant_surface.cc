// Object type "compliant_surface": the iron world's board (docs/algorithms.md §6), its
// padded top modelled as a half-space (the board is larger than the arm's
// reach at that height): the solid below the object's xy plane, +z up out
// of it. What presses on it meets compliant contact (Hertz with
// Hunt–Crossley dissipation), so the force is physical, not a lookup.
//
// State: one value, how far the board was raised [m] along the root's z
// (intervention move_board, world estimate "board_offset_m"). Not drawn for
// the camera: an unbounded plane would fill the image (cgda-view shows the
// default square of WorldObject::shapes).
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/world_object.h"
#include "contact_material.h"

namespace cgda::objects {
namespace {

class CompliantSurface final : public WorldObject {
 public:
  explicit CompliantSurface(const Config& c) : top_(contact_material(c)) {
    top_.shape = ContactSurface::Shape::half_space;
  }

  static PluginDescription describe() {
    PluginDescription d;
    d.summary = "an unbounded compliant plane (the solid below the object's xy plane), e.g. an ironing board's top";
    describe_placement(d);
    describe_contact_material(d);
    return d;
  }

  std::vector<double> initial_state() const override { return {0.0}; }
  std::vector<ContactSurface> contact_surfaces() const override { return {top_}; }
  Eigen::Vector3d displacement(std::span<const double> state) const override {
    return Eigen::Vector3d(0, 0, state[0]);
  }

  void estimate(std::span<const double> state, WorldEstimate& out) const override {
    out["board_offset_m"] = {state[0]};
  }
  void sync(const WorldEstimate& in, std::span<double> state) const override {
    const auto it = in.find("board_offset_m");
    if (it == in.end()) return;
    require(it->second.size() == 1 && std::isfinite(it->second[0]),
            "compliant_surface sync: world estimate 'board_offset_m' must hold one finite value [m]");
    state[0] = it->second[0];
  }

  std::vector<std::string> interventions() const override { return {"move_board"}; }
  void intervene(const std::string&, const Config& params, std::span<double> state) const override {
    for (const char* k : {"dx", "dy"})
      if (params.has(k))
        params.fail(k, "the board top is modelled as an unbounded plane, so only 'dz' (raise/lower, m) moves it");
    state[0] += params.get_number("dz", 0.0, -1.0, 1.0);
  }

 private:
  ContactSurface top_;
};

}  // namespace
}  // namespace cgda::objects

CGDA_PLUGIN(WorldObject, cgda::objects::CompliantSurface, "compliant_surface", "0.1.0")
