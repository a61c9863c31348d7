#include "wall.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "cgda/error.h"
#include "config_vectors.h"
#include "cgda/kinematics.h"

namespace cgda::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

WallGeometry WallGeometry::from_config(const Config& c) {
  WallGeometry w;
  w.rows = static_cast<int>(c.get_int("rows", 8, 1, 256));
  w.cols = static_cast<int>(c.get_int("cols", 8, 1, 256));
  w.cell_width_m = c.get_number("cell_width_m", 0.09, 1e-3, 10);
  w.cell_height_m = c.get_number("cell_height_m", 0.065, 1e-3, 10);
  w.touch_m = c.get_number("touch_m", 0.005, 0, 1);
  w.depth_m = c.get_number("depth_m", 0.05, 0, 1);
  w.pose.translation() = read_vec3(c, "centre_xyz");
  if (c.has("rpy_deg")) {
    const Eigen::Vector3d rpy = read_vec3(c, "rpy_deg") * kDeg;
    w.pose.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  }
  return w;
}

Eigen::Vector3d WallGeometry::cell_centre(int cell) const {
  const int r = cell / cols, c = cell % cols;
  const double y = width_m() / 2 - (c + 0.5) * cell_width_m;
  const double z = height_m() / 2 - (r + 0.5) * cell_height_m;
  return pose * Eigen::Vector3d(0, y, z);
}

int WallGeometry::cell_at(double y, double z) const {
  const double u = (width_m() / 2 - y) / cell_width_m;   // columns from the left end
  const double v = (height_m() / 2 - z) / cell_height_m;  // rows from the top
  if (!(u >= 0 && u < cols && v >= 0 && v < rows)) return -1;
  return static_cast<int>(v) * cols + static_cast<int>(u);
}

void PaintedCells::clear() {
  std::fill(painted_.begin(), painted_.end(), 0);
  count_ = 0;
}

void paint_segment(const WallGeometry& wall, const Eigen::Vector3d& a_root, const Eigen::Vector3d& b_root,
                   PaintedCells& cells) {
  // Into the wall frame; x is the distance into the wall (negative in front).
  const Eigen::Vector3d a = wall.pose.inverse() * a_root;
  const Eigen::Vector3d b = wall.pose.inverse() * b_root;
  const double lo = -wall.touch_m, hi = wall.depth_m;
  // Clip the segment to the paint box's slab lo <= x <= hi.
  double t0 = 0, t1 = 1;
  const double dx = b.x() - a.x();
  if (dx == 0) {
    if (a.x() < lo || a.x() > hi) return;
  } else {
    double ta = (lo - a.x()) / dx, tb = (hi - a.x()) / dx;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return;
  }
  // Grid coordinates: u = columns from the left end, v = rows from the top.
  auto uv = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector2d((wall.width_m() / 2 - p.y()) / wall.cell_width_m,
                           (wall.height_m() / 2 - p.z()) / wall.cell_height_m);
  };
  Eigen::Vector2d p = uv(a + t0 * (b - a));
  const Eigen::Vector2d q = uv(a + t1 * (b - a));
  const Eigen::Vector2d d = q - p;
  // Clip the 2-D segment to the grid rectangle [0, cols] x [0, rows].
  double s0 = 0, s1 = 1;
  const double box_hi[2] = {static_cast<double>(wall.cols), static_cast<double>(wall.rows)};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (p[k] < 0 || p[k] > box_hi[k]) return;
      continue;
    }
    double ta = (0 - p[k]) / d[k], tb = (box_hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
  }
  if (s0 > s1) return;
  const Eigen::Vector2d start = p + s0 * d, end = p + s1 * d;
  auto clampi = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  int cu = clampi(start.x(), wall.cols), cv = clampi(start.y(), wall.rows);
  const int eu = clampi(end.x(), wall.cols), ev = clampi(end.y(), wall.rows);
  // Amanatides-Woo traversal from the start cell to the end cell.
  const Eigen::Vector2d dd = end - start;
  const int su = dd.x() > 0 ? 1 : (dd.x() < 0 ? -1 : 0);
  const int sv = dd.y() > 0 ? 1 : (dd.y() < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  double tdu = su != 0 ? std::abs(1.0 / dd.x()) : inf;
  double tdv = sv != 0 ? std::abs(1.0 / dd.y()) : inf;
  double tmu = su > 0 ? (cu + 1 - start.x()) * tdu : (su < 0 ? (start.x() - cu) * tdu : inf);
  double tmv = sv > 0 ? (cv + 1 - start.y()) * tdv : (sv < 0 ? (start.y() - cv) * tdv : inf);
  cells.paint(cv * wall.cols + cu);
  for (int guard = 0; (cu != eu || cv != ev) && guard < wall.cols + wall.rows + 2; ++guard) {
    if (tmu < tmv) {
      cu += su;
      tmu += tdu;
    } else {
      cv += sv;
      tmv += tdv;
    }
    if (cu < 0 || cu >= wall.cols || cv < 0 || cv >= wall.rows) break;
    cells.paint(cv * wall.cols + cu);
  }
}

}  // namespace cgda::sim
