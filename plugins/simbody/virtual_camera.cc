#include "virtual_camera.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "config_vectors.h"
#include "cgda/kinematics.h"

namespace cgda::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr std::size_t kNoiseTable = 1 << 16;  // a power of two: indexed by masking

// xorshift64*: a few instructions per draw, plenty for pixel noise.
std::uint64_t next(std::uint64_t& s) {
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return s * 0x2545F4914F6CDD1DULL;
}

}  // namespace

VirtualCamera VirtualCamera::from_config(const Config& c) {
  const int w = static_cast<int>(c.get_int("width", 320, 16, 8192));
  const int h = static_cast<int>(c.get_int("height", 240, 16, 8192));
  const double fov = c.get_number("fov_deg", 60, 1, 170);
  const Eigen::Vector3d pos = read_vec3(c, "position_xyz");
  const Eigen::Vector3d at = read_vec3(c, "look_at_xyz");
  if ((at - pos).norm() < 1e-6) c.fail("look_at_xyz", "expected a point away from position_xyz, found the same point");
  const Eigen::Vector3d err = c.has("mounting_error_rpy_deg") ? read_vec3(c, "mounting_error_rpy_deg") : Eigen::Vector3d::Zero();
  const double sigma = c.get_number("noise_sigma", 0, 0, 255);
  const auto seed = static_cast<std::uint64_t>(c.get_int("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  return VirtualCamera(w, h, fov, pos, at, err, sigma, seed);
}

VirtualCamera::VirtualCamera(int width, int height, double fov_deg, const Eigen::Vector3d& position,
                             const Eigen::Vector3d& look_at, const Eigen::Vector3d& err_deg, double noise_sigma,
                             std::uint64_t seed)
    : width_(width), height_(height), rng_(seed) {
  fx_ = (width / 2.0) / std::tan(fov_deg * kDeg / 2);
  cx_ = width / 2.0;
  cy_ = height / 2.0;
  const Eigen::Vector3d z = (look_at - position).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());  // image right
  require(x.norm() > 1e-6, "camera: look_at_xyz straight above or below position_xyz leaves the image's up undefined");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  camera_to_root_.linear() = r * rpy_to_matrix(err_deg.x() * kDeg, err_deg.y() * kDeg, err_deg.z() * kDeg);
  camera_to_root_.translation() = position;
  if (noise_sigma > 0) {
    std::normal_distribution<double> noise(0.0, noise_sigma);
    noise_table_.resize(kNoiseTable);
    for (auto& v : noise_table_) v = static_cast<int>(std::lround(noise(rng_)));
  }
}

bool VirtualCamera::project(const Eigen::Vector3d& p, Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d c = camera_to_root_.inverse() * p;
  if (c.z() <= 1e-9) return false;
  pixel = Eigen::Vector2d(cx_ + fx_ * c.x() / c.z(), cy_ + fx_ * c.y() / c.z());
  return true;
}

Image VirtualCamera::render(const WallGeometry& wall, const PaintedCells& cells) const {
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
  // Rays in the wall frame: origin o, direction d(u, v) = d0 + u du + v dv.
  const Eigen::Isometry3d to_wall = wall.pose.inverse() * camera_to_root_;
  const Eigen::Vector3d o = to_wall.translation();
  const Eigen::Matrix3d r = to_wall.linear();
  const double half_w = wall.width_m() / 2, half_h = wall.height_m() / 2;
  const double line = colours.grid_line_fraction;
  std::uint64_t state = rng_() | 1;  // never 0: xorshift would stay there
  // d is affine in (col, row): one row's part once, then one column's term
  // a pixel.
  const Eigen::Vector3d r0 = r.col(0), r1 = r.col(1), r2 = r.col(2);
  for (int row = 0; row < height_; ++row) {
    const Eigen::Vector3d row_part = ((row + 0.5 - cy_) / fx_) * r1 + r2;
    for (int col = 0; col < width_; ++col) {
      const Eigen::Vector3d d = ((col + 0.5 - cx_) / fx_) * r0 + row_part;
      const std::uint8_t* colour = colours.background;
      if (std::abs(d.x()) > 1e-12) {
        const double t = -o.x() / d.x();  // hit the plane x = 0
        if (t > 0) {
          const double y = o.y() + t * d.y(), z = o.z() + t * d.z();
          const double u = (half_w - y) / wall.cell_width_m, v = (half_h - z) / wall.cell_height_m;
          if (u >= 0 && u < wall.cols && v >= 0 && v < wall.rows) {
            const int cu = static_cast<int>(u), cv = static_cast<int>(v);
            const double fu = u - cu, fv = v - cv;
            // Lines only between cells: the wall's outline stays a clean edge.
            const bool on_line = (fu < line && cu > 0) || (fu > 1 - line && cu < wall.cols - 1) ||
                                 (fv < line && cv > 0) || (fv > 1 - line && cv < wall.rows - 1);
            colour = on_line ? colours.grid : (cells.painted(cv * wall.cols + cu) ? colours.paint : colours.wall);
          }
        }
      }
      std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(row) * width_ + col) * 3];
      if (noise_table_.empty()) {
        std::copy(colour, colour + 3, px);
        continue;
      }
      const std::uint64_t bits = next(state);  // 16 bits for each channel
      for (int k = 0; k < 3; ++k) {
        const int offset = noise_table_[(bits >> (16 * k)) & (kNoiseTable - 1)];
        px[k] = static_cast<std::uint8_t>(std::clamp(colour[k] + offset, 0, 255));
      }
    }
  }
  return img;
}

}  // namespace cgda::sim
