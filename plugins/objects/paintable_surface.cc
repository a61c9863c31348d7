// Object type "paintable_surface": the paint world's wall (docs/algorithms.md §6), a
// vertical grid of rows x cols cells. A cell is painted when the brush tip
// touches it: the tip lies inside the cell's box, from `touch_m` in front of
// the wall plane to `depth_m` behind it. Painting follows the tip's path,
// not only its end points: every cell a tip segment crosses inside that box
// is marked (grid traversal), so a coarse path never skips a cell.
//
// Object frame: origin at the wall's centre, x = normal pointing away from
// the robot (into the wall), y = towards the robot's left along the wall,
// z = up along the wall.
//
// State: one value per cell, 1 painted, 0 clean, in the order of the
// "painted_cells" world estimate: row-major, row 0 = top row, column 0 =
// the robot's left end of the row (the +y end of the wall when the robot
// faces it), i.e. reading order as the robot and its camera see the wall.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/plugin.h"
#include "cgda/world_object.h"
#include "contact_material.h"

namespace cgda::objects {
namespace {

// Colours as the camera sees the wall (RGB); painted_area relies only on the
// wall being brighter or more saturated than the background, never on these.
constexpr std::uint8_t kWall[3] = {235, 235, 230};
constexpr std::uint8_t kPaint[3] = {200, 40, 35};
constexpr std::uint8_t kGrid[3] = {80, 80, 80};
constexpr double kGridLine = 0.04;  // line half-width, fraction of a cell side
constexpr double kBoard = 0.02;     // the wall's thickness behind its plane [m]

class PaintableSurface final : public WorldObject {
 public:
  // Its keys, declared once (cgda/options.h); the placement keys are the
  // simulator's.
  struct Options {
    int rows = 8;
    int cols = 8;
    double cell_width_m = 0.09;
    double cell_height_m = 0.065;
    double touch_m = 0.005;
    double depth_m = 0.05;
    void visit(Keys& keys) {
      keys("rows", rows, "cell rows", {.min = 1, .max = 256});
      keys("cols", cols, "cell columns", {.min = 1, .max = 256});
      keys("cell_width_m", cell_width_m, "cell width (along y)", {.min = 1e-3, .max = 10, .unit = "m"});
      keys("cell_height_m", cell_height_m, "cell height (along z)", {.min = 1e-3, .max = 10, .unit = "m"});
      keys("touch_m", touch_m, "the tip paints from this far in front of the plane ...",
           {.min = 0, .max = 1, .unit = "m"});
      keys("depth_m", depth_m, "... to this far behind it (bristles bend)", {.min = 0, .max = 1, .unit = "m"});
    }
  };

  explicit PaintableSurface(const Config& c) : PaintableSurface(read_keys<Options>(c)) {}
  explicit PaintableSurface(const Options& o)
      : rows_(o.rows),
        cols_(o.cols),
        cell_width_(o.cell_width_m),
        cell_height_(o.cell_height_m),
        touch_(o.touch_m),
        depth_(o.depth_m) {}

  static PluginDescription describe() {
    PluginDescription d;
    d.summary = "a wall of rows x cols cells the tool paints along its path; drawn for the camera with its painted "
                "cells";
    describe_placement(d);
    const auto keys = declared_keys<Options>();
    d.keys.insert(d.keys.end(), keys.begin(), keys.end());
    d.gives = {"painted_percent"};
    return d;
  }

  std::vector<double> initial_state() const override { return std::vector<double>(cells(), 0.0); }
  bool follows_tool() const override { return true; }

  // Paints every cell the tip segment a -> b crosses inside the paint box.
  // Exact for the straight segment (2-D DDA over the grid).
  void tool_moved(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::span<double> state) const override {
    // x is the distance into the wall (negative in front).
    const double lo = -touch_, hi = depth_;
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
      return Eigen::Vector2d((width_m() / 2 - p.y()) / cell_width_, (height_m() / 2 - p.z()) / cell_height_);
    };
    Eigen::Vector2d p = uv(a + t0 * (b - a));
    const Eigen::Vector2d q = uv(a + t1 * (b - a));
    const Eigen::Vector2d d = q - p;
    // Clip the 2-D segment to the grid rectangle [0, cols] x [0, rows].
    double s0 = 0, s1 = 1;
    const double box_hi[2] = {static_cast<double>(cols_), static_cast<double>(rows_)};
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
    int cu = clampi(start.x(), cols_), cv = clampi(start.y(), rows_);
    const int eu = clampi(end.x(), cols_), ev = clampi(end.y(), rows_);
    // Amanatides-Woo traversal from the start cell to the end cell.
    const Eigen::Vector2d dd = end - start;
    const int su = dd.x() > 0 ? 1 : (dd.x() < 0 ? -1 : 0);
    const int sv = dd.y() > 0 ? 1 : (dd.y() < 0 ? -1 : 0);
    const double inf = std::numeric_limits<double>::infinity();
    double tdu = su != 0 ? std::abs(1.0 / dd.x()) : inf;
    double tdv = sv != 0 ? std::abs(1.0 / dd.y()) : inf;
    double tmu = su > 0 ? (cu + 1 - start.x()) * tdu : (su < 0 ? (start.x() - cu) * tdu : inf);
    double tmv = sv > 0 ? (cv + 1 - start.y()) * tdv : (sv < 0 ? (start.y() - cv) * tdv : inf);
    state[static_cast<std::size_t>(cv * cols_ + cu)] = 1;
    for (int guard = 0; (cu != eu || cv != ev) && guard < cols_ + rows_ + 2; ++guard) {
      if (tmu < tmv) {
        cu += su;
        tmu += tdu;
      } else {
        cv += sv;
        tmv += tdv;
      }
      if (cu < 0 || cu >= cols_ || cv < 0 || cv >= rows_) break;
      state[static_cast<std::size_t>(cv * cols_ + cu)] = 1;
    }
  }

  std::string unreached(std::span<const double> swept) const override {
    std::string missing;
    int count = 0;
    for (int c = 0; c < cells(); ++c) {
      if (swept[static_cast<std::size_t>(c)] > 0.5) continue;
      if (count++ < 8)
        missing += fmt::format("{}(row {}, col {}, centre y {:.3f} z {:.3f} in the wall frame)",
                               missing.empty() ? "" : ", ", c / cols_, c % cols_, cell_y(c % cols_), cell_z(c / cols_));
    }
    if (count == 0) return {};
    return fmt::format("{} of {} cells the tool cannot reach: {}{}", count, cells(), missing, count > 8 ? ", ..." : "");
  }

  // Rays in the wall frame: origin o, direction d(col, row) = d0 + col du + row dv.
  void draw(const CameraView& camera, std::span<const double> state, Image& image,
            std::vector<double>& depth) const override {
    const Eigen::Vector3d o = camera.camera_to_object.translation();
    const Eigen::Matrix3d r = camera.camera_to_object.linear();
    // Locals, not members or references: every byte written to the image
    // may alias them for the compiler, which would reload them per pixel.
    const int width = camera.width, height_px = camera.height, rows = rows_, cols = cols_;
    const double fx = camera.fx, cx = camera.cx, cy = camera.cy, cell_w = cell_width_, cell_h = cell_height_;
    const double half_w = width_m() / 2, half_h = height_m() / 2;
    std::uint8_t* const rgb = image.rgb.data();
    double* const z_buffer = depth.data();
    const double* const cells = state.data();
    // d is affine in (col, row): one row's part once, then one column's term
    // a pixel.
    const Eigen::Vector3d r0 = r.col(0), r1 = r.col(1), r2 = r.col(2);
    // Only the pixels whose rays can hit the wall: with its four corners in
    // front of the camera, its image is the convex quadrilateral of theirs,
    // inside their bounding box (a pixel of margin for rounding). Every
    // pixel outside it would miss the wall in the test below anyway, so the
    // image is the same, at the cost of the wall's pixels alone.
    int row_begin = 0, row_end = height_px, col_begin = 0, col_end = width;
    {
      double lo_c = 1e300, hi_c = -1e300, lo_r = 1e300, hi_r = -1e300;
      bool in_front = true;
      for (const double y : {-half_w, half_w})
        for (const double z : {-half_h, half_h}) {
          const Eigen::Vector3d p = r.transpose() * (Eigen::Vector3d(0, y, z) - o);  // camera frame
          if (!(p.z() > 1e-9)) in_front = false;
          const double c = cx + fx * p.x() / p.z() - 0.5, rr = cy + fx * p.y() / p.z() - 0.5;
          lo_c = std::min(lo_c, c), hi_c = std::max(hi_c, c), lo_r = std::min(lo_r, rr), hi_r = std::max(hi_r, rr);
        }
      if (in_front) {
        const auto clamp_to = [](double v, int n) { return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n))); };
        col_begin = clamp_to(std::floor(lo_c) - 1, width), col_end = clamp_to(std::ceil(hi_c) + 2, width);
        row_begin = clamp_to(std::floor(lo_r) - 1, height_px), row_end = clamp_to(std::ceil(hi_r) + 2, height_px);
      }
    }
    for (int row = row_begin; row < row_end; ++row) {
      const Eigen::Vector3d row_part = ((row + 0.5 - cy) / fx) * r1 + r2;
      for (int col = col_begin; col < col_end; ++col) {
        const Eigen::Vector3d d = ((col + 0.5 - cx) / fx) * r0 + row_part;
        if (!(std::abs(d.x()) > 1e-12)) continue;
        const double t = -o.x() / d.x();  // hit the plane x = 0, t = depth along the camera's z
        const std::size_t pixel = static_cast<std::size_t>(row) * width + col;
        if (!(t > 0) || !(t < z_buffer[pixel])) continue;
        const double y = o.y() + t * d.y(), z = o.z() + t * d.z();
        const double u = (half_w - y) / cell_w, v = (half_h - z) / cell_h;
        if (!(u >= 0 && u < cols && v >= 0 && v < rows)) continue;
        const int cu = static_cast<int>(u), cv = static_cast<int>(v);
        const double fu = u - cu, fv = v - cv;
        // Lines only between cells: the wall's outline stays a clean edge.
        const bool on_line = (fu < kGridLine && cu > 0) || (fu > 1 - kGridLine && cu < cols - 1) ||
                             (fv < kGridLine && cv > 0) || (fv > 1 - kGridLine && cv < rows - 1);
        const std::uint8_t* colour = on_line ? kGrid : (cells[cv * cols + cu] > 0.5 ? kPaint : kWall);
        std::uint8_t* px = rgb + pixel * 3;
        px[0] = colour[0], px[1] = colour[1], px[2] = colour[2];
        z_buffer[pixel] = t;
      }
    }
  }

  // The wall itself, a board behind its cells that the arm's links stay out
  // of (the brush paints it without pressing on it: no contact shape).
  std::vector<ContactSurface> solids() const override {
    ContactSurface board;
    board.shape = ContactSurface::Shape::box;
    board.half_extents_m = Eigen::Vector3d(kBoard / 2, width_m() / 2, height_m() / 2);
    board.pose = Eigen::Translation3d(kBoard / 2, 0, 0);
    return {board};
  }

  // One cells shape on the wall plane: its x runs along the rows from the
  // robot's left end (-y here), its y down the wall (-z), so that cell
  // (row, col) is state[row * cols + col] as in the estimate's order.
  void shapes(std::span<const double> state, std::vector<SceneShape>& out) const override {
    SceneShape s;
    s.kind = SceneShape::Kind::cells;
    Eigen::Matrix3d axes;
    axes.col(0) = -Eigen::Vector3d::UnitY(), axes.col(1) = -Eigen::Vector3d::UnitZ(), axes.col(2) = Eigen::Vector3d::UnitX();
    s.pose.linear() = axes;
    s.half_extents = Eigen::Vector3d(width_m() / 2, height_m() / 2, 0);
    s.rows = rows_, s.cols = cols_;
    s.on.reserve(state.size());
    for (double v : state) s.on.push_back(v > 0.5 ? 1 : 0);
    s.rgb = {kWall[0] / 255.0, kWall[1] / 255.0, kWall[2] / 255.0};
    s.on_rgb = {kPaint[0] / 255.0, kPaint[1] / 255.0, kPaint[2] / 255.0};
    out.push_back(std::move(s));
  }

  void estimate(std::span<const double> state, WorldEstimate& out) const override {
    out["painted_cells"].assign(state.begin(), state.end());
  }
  void sync(const WorldEstimate& in, std::span<double> state) const override {
    const auto it = in.find("painted_cells");
    if (it == in.end()) return;
    require(static_cast<int>(it->second.size()) == cells(),
            fmt::format("paintable_surface sync: world estimate 'painted_cells' has {} values, expected {} (one per "
                        "wall cell)",
                        it->second.size(), cells()));
    for (int c = 0; c < cells(); ++c)
      state[static_cast<std::size_t>(c)] = it->second[static_cast<std::size_t>(c)] > 0.5 ? 1.0 : 0.0;
  }

  std::vector<std::string> feature_names() const override { return {"painted_percent"}; }
  void features(std::span<const double> state, std::span<double> out) const override {
    int count = 0;
    for (double v : state) count += v > 0.5;
    out[0] = 100.0 * count / cells();  // docs/algorithms.md §6: painted cells / all cells * 100
  }

  std::vector<std::string> interventions() const override { return {"paint_cells", "clean_cells"}; }
  void intervene(const std::string& what, const Config& params, std::span<double> state) const override {
    const std::vector<double> cells_given = params.get_numbers("cells");
    for (double c : cells_given)
      if (!(c >= 0 && c < cells() && c == std::floor(c)))
        params.fail("cells", fmt::format("expected cell indices 0..{}, found {}", cells() - 1, c));
    for (double c : cells_given) state[static_cast<std::size_t>(c)] = what == "paint_cells" ? 1.0 : 0.0;
  }

 private:
  int cells() const { return rows_ * cols_; }
  double width_m() const { return cols_ * cell_width_; }
  double height_m() const { return rows_ * cell_height_; }
  double cell_y(int col) const { return width_m() / 2 - (col + 0.5) * cell_width_; }
  double cell_z(int row) const { return height_m() / 2 - (row + 0.5) * cell_height_; }

  int rows_, cols_;
  double cell_width_, cell_height_;
  double touch_, depth_;
};

}  // namespace
}  // namespace cgda::objects

CGDA_PLUGIN(WorldObject, cgda::objects::PaintableSurface, "paintable_surface", "0.1.0")
