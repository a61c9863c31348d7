#include "snapshot.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/error.h"

namespace cgda::view {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Eye {
  Eigen::Isometry3d root_to_camera;  // OpenCV axes: x right, y down, z forward
  double f = 1, cx = 0, cy = 0;
  Eigen::Vector3d camera(const Eigen::Vector3d& p) const { return root_to_camera * p; }
  cv::Point2d pixel(const Eigen::Vector3d& c) const { return {cx + f * c.x() / c.z(), cy + f * c.y() / c.z()}; }
};

// What is painted: a polygon or a round blob (a capsule's cross-section
// along its axis is drawn as a thick line with round caps).
struct Item {
  double depth = 0;
  std::vector<Eigen::Vector3d> polygon;  // root frame
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  // capsule ends, when polygon is empty
  double radius = 0;
  cv::Scalar bgr;
  bool outline = false;
};

cv::Scalar bgr_of(const std::array<double, 3>& rgb, double shade = 1.0) {
  return {255 * std::clamp(rgb[2] * shade, 0.0, 1.0), 255 * std::clamp(rgb[1] * shade, 0.0, 1.0),
          255 * std::clamp(rgb[0] * shade, 0.0, 1.0)};
}

void add_quad(std::vector<Item>& items, const Eigen::Isometry3d& pose, double x0, double x1, double y0, double y1,
              double z, const std::array<double, 3>& rgb, const Eigen::Vector3d& light) {
  Item it;
  for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) it.polygon.push_back(pose * Eigen::Vector3d(x, y, z));
  const Eigen::Vector3d n = pose.linear().col(2);
  it.bgr = bgr_of(rgb, 0.65 + 0.35 * std::abs(n.dot(light)));
  it.outline = true;
  items.push_back(std::move(it));
}

void add_shape(std::vector<Item>& items, const SceneShape& s, const Eigen::Vector3d& light) {
  const Eigen::Vector3d h = s.half_extents;
  switch (s.kind) {
    case SceneShape::Kind::plane: add_quad(items, s.pose, -h.x(), h.x(), -h.y(), h.y(), 0, s.rgb, light); break;
    case SceneShape::Kind::cells:
      for (int r = 0; r < s.rows; ++r)
        for (int c = 0; c < s.cols; ++c) {
          const double x0 = -h.x() + 2 * h.x() * c / s.cols, x1 = -h.x() + 2 * h.x() * (c + 1) / s.cols;
          const double y0 = -h.y() + 2 * h.y() * r / s.rows, y1 = -h.y() + 2 * h.y() * (r + 1) / s.rows;
          const bool on = s.on.at(static_cast<std::size_t>(r * s.cols + c)) != 0;
          add_quad(items, s.pose, x0, x1, y0, y1, 0, on ? s.on_rgb : s.rgb, light);
        }
      break;
    case SceneShape::Kind::box:
      for (int axis = 0; axis < 3; ++axis)
        for (const double side : {-1.0, 1.0}) {
          // The face at side * h[axis] along `axis`, as a quad in a frame whose z is that axis.
          Eigen::Isometry3d face = s.pose;
          Eigen::Matrix3d r;
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          r.col(0) = Eigen::Vector3d::Unit(u), r.col(1) = Eigen::Vector3d::Unit(v), r.col(2) = Eigen::Vector3d::Unit(axis);
          face = face * Eigen::Isometry3d(r);
          add_quad(items, face, -h[u], h[u], -h[v], h[v], side * h[axis], s.rgb, light);
        }
      break;
    case SceneShape::Kind::cylinder: {  // drawn as its axis, as thick as it is
      Item it;
      it.a = s.pose * Eigen::Vector3d(0, 0, -h.z()), it.b = s.pose * Eigen::Vector3d(0, 0, h.z());
      it.radius = s.radius;
      it.bgr = bgr_of(s.rgb);
      items.push_back(std::move(it));
      break;
    }
    case SceneShape::Kind::sphere: {
      Item it;
      it.a = it.b = s.pose.translation();
      it.radius = s.radius;
      it.bgr = bgr_of(s.rgb);
      items.push_back(std::move(it));
      break;
    }
  }
}

// Looks at the centre of everything the run shows, from behind and to the
// right of the robot and above it, far enough to see it all.
Eye eye_for(const std::vector<Scene>& scenes, int width, int height) {
  Eigen::AlignedBox3d box;
  for (const Scene& s : scenes) {
    for (const SceneLink& l : s.links) box.extend(l.a), box.extend(l.b);
    for (const SceneShape& v : s.visuals) box.extend(v.pose.translation());
    for (const SceneObject& o : s.objects)
      for (const SceneShape& sh : o.shapes) {
        const double r = std::max({sh.half_extents.norm(), sh.radius, 0.01});
        box.extend(sh.pose.translation() + Eigen::Vector3d::Constant(r * 0.5));
        box.extend(sh.pose.translation() - Eigen::Vector3d::Constant(r * 0.5));
      }
  }
  if (box.isEmpty()) box.extend(Eigen::Vector3d::Zero());
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(0.25, box.diagonal().norm() / 2);
  const double fov = 40 * kPi / 180;
  const Eigen::Vector3d back = Eigen::Vector3d(-1.0, -0.9, 0.55).normalized();
  const Eigen::Vector3d from = centre + back * (radius / std::sin(fov / 2)) * 0.95;
  const Eigen::Vector3d z = (centre - from).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x, r.col(1) = y, r.col(2) = z;  // camera axes in the root frame
  Eigen::Isometry3d camera_to_root = Eigen::Isometry3d::Identity();
  camera_to_root.linear() = r, camera_to_root.translation() = from;
  Eye e;
  e.root_to_camera = camera_to_root.inverse();
  e.f = (height / 2.0) / std::tan(fov / 2);
  e.cx = width / 2.0, e.cy = height / 2.0;
  return e;
}

}  // namespace

std::vector<unsigned char> snapshot_png(const Replay& replay, const SnapshotOptions& options) {
  require(!replay.scenes.empty(), "a replay without frames has nothing to draw");
  const int n = static_cast<int>(replay.scenes.size());
  const int index = options.frame < 0 ? n - 1 : options.frame;
  if (index >= n) throw Error(fmt::format("--frame {}: the replay has frames 0 to {}", options.frame, n - 1));
  const Scene& scene = replay.scenes[static_cast<std::size_t>(index)];
  const int w = options.width, h = options.height;
  const int ss = 2;  // drawn at twice the size and shrunk: smooth edges
  const Eye eye = eye_for(replay.scenes, w * ss, h * ss);
  const Eigen::Vector3d light = -(eye.root_to_camera.linear().transpose().col(2));

  std::vector<Item> items;
  for (const SceneObject& o : scene.objects)
    for (const SceneShape& s : o.shapes) add_shape(items, s, light);
  for (const SceneShape& v : scene.visuals) add_shape(items, v, light);
  for (const SceneLink& l : scene.links) {
    Item it;
    it.a = l.a, it.b = l.b, it.radius = l.radius;
    it.bgr = l.name == "tool" ? cv::Scalar(40, 170, 240) : cv::Scalar(170, 120, 60);
    items.push_back(std::move(it));
  }
  for (Item& it : items) {
    if (it.polygon.empty()) {
      it.depth = eye.camera((it.a + it.b) / 2).z();
    } else {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& p : it.polygon) c += p;
      it.depth = eye.camera(c / static_cast<double>(it.polygon.size())).z();
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });

  cv::Mat image(h * ss, w * ss, CV_8UC3);
  for (int row = 0; row < image.rows; ++row)  // a soft vertical gradient
    image.row(row).setTo(cv::Scalar(250 - 30.0 * row / image.rows, 246 - 26.0 * row / image.rows, 240 - 20.0 * row / image.rows));
  const double shift = 1 << 4;
  auto px = [&](const Eigen::Vector3d& p, bool& ok) {
    const Eigen::Vector3d c = eye.camera(p);
    ok = ok && c.z() > 1e-3;
    const cv::Point2d q = eye.pixel(c);
    return cv::Point(static_cast<int>(std::lround(q.x * shift)), static_cast<int>(std::lround(q.y * shift)));
  };
  for (const Item& it : items) {
    bool ok = true;
    if (!it.polygon.empty()) {
      std::vector<cv::Point> poly;
      for (const auto& p : it.polygon) poly.push_back(px(p, ok));
      if (!ok) continue;
      cv::fillConvexPoly(image, poly, it.bgr, cv::LINE_AA, 4);
      if (it.outline) cv::polylines(image, poly, true, it.bgr * 0.8, 1, cv::LINE_AA, 4);
    } else {
      const cv::Point a = px(it.a, ok), b = px(it.b, ok);
      if (!ok) continue;
      const double z = eye.camera((it.a + it.b) / 2).z();
      const int thick = std::max(2, static_cast<int>(std::lround(2 * eye.f * it.radius / z)));
      cv::line(image, a, b, it.bgr * 0.7, thick + 2 * ss, cv::LINE_AA, 4);
      cv::line(image, a, b, it.bgr, thick, cv::LINE_AA, 4);
    }
  }
  // The tool's trail up to this frame.
  std::vector<cv::Point> trail;
  for (int k = 0; k <= index; ++k) {
    bool ok = true;
    const cv::Point p = px(replay.scenes[static_cast<std::size_t>(k)].tool, ok);
    if (ok) trail.push_back(p);
  }
  if (trail.size() > 1) cv::polylines(image, trail, false, cv::Scalar(30, 140, 230), 2 * ss, cv::LINE_AA, 4);

  cv::Mat out;
  cv::resize(image, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  const auto& doc = replay.document;
  std::string title = fmt::format("{} ({}), frame {} of {}", doc.value("action", std::string()),
                                  doc.value("strategy", std::string()), index, n - 1);
  cv::putText(out, title, {14, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  cv::putText(out, doc.value("config", std::string()), {14, 54}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(80, 80, 80), 1,
              cv::LINE_AA);
  std::vector<unsigned char> png;
  cv::imencode(".png", out, png);
  return png;
}

}  // namespace cgda::view
