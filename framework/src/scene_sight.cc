// arm_cover() and the ray tests it is made of (cgda/scene.h). Plain
// geometry on the scene's shapes, so that it holds for every simulator that
// describes its state (Simulator::scene()) and for every robot the mind is
// synced to, real or simulated.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "cgda/scene.h"

namespace cgda {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;

// The nearer of the two roots of t^2 + 2 b t + c = 0 that lies ahead (t > 0).
double ahead(double b, double c) {
  const double h = b * b - c;
  if (h < 0) return kNone;
  const double s = std::sqrt(h);
  if (-b - s > 0) return -b - s;
  if (-b + s > 0) return -b + s;
  return kNone;
}

// A ray against the rectangle |x| <= hx, |y| <= hy of the local z = 0 plane.
double rectangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double hx, double hy) {
  if (std::abs(d.z()) < kTiny) return kNone;
  const double t = -o.z() / d.z();
  if (!(t > 0)) return kNone;
  const Eigen::Vector3d p = o + t * d;
  return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy ? t : kNone;
}

// A ray against the box |x_i| <= h_i (slabs).
double box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h) {
  double near = -kNone, far = kNone;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < kTiny) {
      if (std::abs(o[i]) > h[i]) return kNone;
      continue;
    }
    double t0 = (-h[i] - o[i]) / d[i], t1 = (h[i] - o[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
    if (near > far) return kNone;
  }
  if (near > 0) return near;
  return far > 0 ? far : kNone;  // from inside: where it leaves
}

// A ray against the cylinder of radius r about the local z axis, |z| <= hz,
// with its caps.
double cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz) {
  double best = kNone;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kTiny) {
    const double b = (o.x() * d.x() + o.y() * d.y()) / a, c = (o.x() * o.x() + o.y() * o.y() - r * r) / a;
    const double t = ahead(b, c);
    if (t < kNone && std::abs(o.z() + t * d.z()) <= hz) best = t;
  }
  if (std::abs(d.z()) > kTiny)
    for (const double z : {-hz, hz}) {
      const double t = (z - o.z()) / d.z();
      if (!(t > 0) || t >= best) continue;
      const Eigen::Vector3d p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() <= r * r) best = t;
    }
  return best;
}


double sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r) { return ahead(o.dot(d), o.squaredNorm() - r * r); }

// The shape against a ray already in its own frame (the pose is rigid, so
// distances are kept).
double local_hit(const SceneShape& shape, const Eigen::Vector3d& lo, const Eigen::Vector3d& ld) {
  const Eigen::Vector3d& h = shape.half_extents;
  switch (shape.kind) {
    case SceneShape::Kind::plane:
    case SceneShape::Kind::cells: return rectangle(lo, ld, h.x(), h.y());
    case SceneShape::Kind::box: return box(lo, ld, h);
    case SceneShape::Kind::sphere: return sphere(lo, ld, shape.radius);
    case SceneShape::Kind::cylinder: return cylinder(lo, ld, shape.radius, h.z());
  }
  return kNone;
}

// A shape with its pose inverted once, for many rays.
struct Placed {
  const SceneShape* shape;
  Eigen::Isometry3d to_local;
  double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    return local_hit(*shape, to_local * o, to_local.linear() * d);
  }
};
std::vector<Placed> placed(const std::vector<SceneShape>& shapes) {
  std::vector<Placed> out;
  out.reserve(shapes.size());
  for (const SceneShape& s : shapes) out.push_back({&s, s.pose.inverse()});
  return out;
}

}  // namespace

double ray_hit(const SceneShape& shape, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  return Placed{&shape, shape.pose.inverse()}.hit(o, d);
}

double ray_hit(const SceneLink& link, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d ab = link.b - link.a, ao = o - link.a;
  const double length2 = ab.squaredNorm();
  if (length2 < kTiny) return sphere(o - link.a, d, link.radius);
  // The infinite cylinder about the segment, kept where the hit projects
  // inside the segment; otherwise the end sphere on that side.
  const double abd = ab.dot(d), abo = ab.dot(ao);
  const double a = length2 - abd * abd;
  if (a > kTiny) {
    const double b = (length2 * ao.dot(d) - abo * abd) / a;
    const double c = (length2 * ao.squaredNorm() - abo * abo - link.radius * link.radius * length2) / a;
    const double t = ahead(b, c);
    if (t < kNone) {
      const double along = abo + t * abd;
      if (along >= 0 && along <= length2) return t;
    }
  }
  return std::min(sphere(o - link.a, d, link.radius), sphere(o - link.b, d, link.radius));
}

std::vector<ArmCover> arm_cover(const Scene& scene, int stride) {
  std::vector<ArmCover> out;
  if (!scene.has_camera || stride < 1) return out;
  const SceneCamera& cam = scene.camera;
  const Eigen::Vector3d origin = cam.pose.translation();
  // Each link's bounding sphere, seen from the camera: a ray that passes
  // outside it is not tested against the capsule (most rays, most links).
  struct Bound {
    Eigen::Vector3d centre;
    double radius2;
  };
  std::vector<Bound> bounds;
  bounds.reserve(scene.links.size());
  for (const SceneLink& l : scene.links) {
    const double r = (l.b - l.a).norm() / 2 + l.radius;
    bounds.push_back({(l.a + l.b) / 2 - origin, r * r});
  }
  for (const SceneObject& object : scene.objects) {
    if (!object.watched) continue;
    ArmCover cover;
    cover.object = object.name;
    std::map<std::string, long> by_link;
    const std::vector<Placed> shapes = placed(object.shapes), visuals = placed(scene.visuals);
    for (int row = stride / 2; row < cam.height; row += stride)
      for (int col = stride / 2; col < cam.width; col += stride) {
        const Eigen::Vector3d ray((col + 0.5 - cam.cx) / cam.fx, (row + 0.5 - cam.cy) / cam.fx, 1.0);
        const Eigen::Vector3d d = cam.pose.linear() * ray.normalized();
        double seen = kNone;
        for (const Placed& s : shapes) seen = std::min(seen, s.hit(origin, d));
        if (seen == kNone) continue;
        ++cover.pixels;
        double nearest = seen;
        const std::string* by = nullptr;
        for (std::size_t k = 0; k < scene.links.size(); ++k) {
          const Bound& b = bounds[k];
          if (b.centre.cross(d).squaredNorm() > b.radius2) continue;  // the ray's distance from its centre
          if (const double t = ray_hit(scene.links[k], origin, d); t < nearest) nearest = t, by = &scene.links[k].name;
        }
        for (std::size_t k = 0; k < scene.visuals.size(); ++k)
          if (const double t = visuals[k].hit(origin, d); t < nearest)
            nearest = t, by = k < scene.visual_links.size() ? &scene.visual_links[k] : nullptr;
        if (nearest < seen) {
          ++cover.covered;
          ++by_link[by ? *by : std::string("link")];
        }
      }
    cover.by_link.assign(by_link.begin(), by_link.end());
    std::stable_sort(cover.by_link.begin(), cover.by_link.end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
    out.push_back(std::move(cover));
  }
  return out;
}

}  // namespace cgda
