#include "scene_json.h"

#include <cstddef>
#include <string>

namespace cgda::view {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json pose(const Eigen::Isometry3d& p) {
  const Eigen::Matrix4d m = p.matrix();  // column-major storage, as three.js reads it
  return nlohmann::json(std::vector<double>(m.data(), m.data() + 16));
}

nlohmann::json rgb(const std::array<double, 3>& c) { return {c[0], c[1], c[2]}; }

const char* kind_name(SceneShape::Kind k) {
  switch (k) {
    case SceneShape::Kind::box: return "box";
    case SceneShape::Kind::sphere: return "sphere";
    case SceneShape::Kind::plane: return "plane";
    case SceneShape::Kind::cells: return "cells";
    case SceneShape::Kind::cylinder: return "cylinder";
  }
  return "box";
}

nlohmann::json shape_json(const SceneShape& s) {
  nlohmann::json j{{"kind", kind_name(s.kind)}, {"pose", pose(s.pose)}, {"color", rgb(s.rgb)}};
  switch (s.kind) {
    case SceneShape::Kind::sphere: j["radius"] = s.radius; break;
    case SceneShape::Kind::cylinder:
      j["radius"] = s.radius, j["half_extents"] = vec(s.half_extents);
      break;
    case SceneShape::Kind::cells: {
      std::string on(s.on.size(), '0');
      for (std::size_t k = 0; k < s.on.size(); ++k) on[k] = s.on[k] ? '1' : '0';
      j["rows"] = s.rows, j["cols"] = s.cols, j["on"] = on, j["on_color"] = rgb(s.on_rgb);
      [[fallthrough]];
    }
    default: j["half_extents"] = vec(s.half_extents);
  }
  return j;
}

}  // namespace

nlohmann::json links_json(const Scene& scene) {
  nlohmann::json links = nlohmann::json::array();
  for (const SceneLink& l : scene.links)
    links.push_back({{"name", l.name}, {"a", vec(l.a)}, {"b", vec(l.b)}, {"radius", l.radius}});
  return links;
}

nlohmann::json frame_json(const Scene& scene) {
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : scene.objects) {
    nlohmann::json shapes = nlohmann::json::array();
    for (const SceneShape& s : o.shapes) shapes.push_back(shape_json(s));
    objects.push_back({{"name", o.name}, {"type", o.type}, {"shapes", std::move(shapes)}});
  }
  nlohmann::json visuals = nlohmann::json::array();
  for (const SceneShape& s : scene.visuals) visuals.push_back(shape_json(s));
  return {{"joints", scene.joints},
          {"tool", vec(scene.tool)},
          {"links", links_json(scene)},
          {"visuals", std::move(visuals)},
          {"objects", std::move(objects)}};
}

nlohmann::json camera_json(const Scene& scene) {
  if (!scene.has_camera) return nullptr;
  const SceneCamera& c = scene.camera;
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"cx", c.cx}, {"cy", c.cy}, {"pose", pose(c.pose)}};
}

}  // namespace cgda::view
