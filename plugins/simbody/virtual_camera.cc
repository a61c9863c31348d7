#include "virtual_camera.h"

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
  const int w = c.get_int_as<int>("width", 320, 16, 8192);
  const int h = c.get_int_as<int>("height", 240, 16, 8192);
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

CameraView VirtualCamera::view(const Eigen::Isometry3d& root_to_object) const {
  CameraView v;
  v.width = width_;
  v.height = height_;
  v.fx = fx_;
  v.cx = cx_;
  v.cy = cy_;
  v.camera_to_object = root_to_object * camera_to_root_;
  return v;
}

namespace {

// Where `object` alone covers the frame: its depth per pixel (+inf elsewhere).
void draw_alone(const CameraView& view, const DrawnObject& object, Image& scratch, std::vector<double>& depth) {
  scratch.width = view.width;
  scratch.height = view.height;
  const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
  scratch.rgb.resize(pixels * 3);
  depth.assign(pixels, std::numeric_limits<double>::infinity());
  object.object->draw(view, object.state, scratch, depth);
}

}  // namespace

bool VirtualCamera::draws_itself(const WorldObject& object, std::span<const double> state) {
  Image scratch;
  std::vector<double> depth;
  for (const double x : {-1.5, 1.5})
    for (const double y : {-1.5, 1.5})
      for (const double z : {-1.5, 1.5}) {
        const VirtualCamera corner(48, 48, 120, {x, y, z}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, 1);
        const DrawnObject o{&object, Eigen::Isometry3d::Identity(), state, false};
        draw_alone(corner.view(o.root_to_object), o, scratch, depth);
        if (std::any_of(depth.begin(), depth.end(), [](double d) { return std::isfinite(d); })) return true;
      }
  return false;
}

std::vector<Sight> VirtualCamera::sights(std::span<const DrawnObject> objects,
                                         const std::vector<double>& composed) const {
  std::vector<Sight> out;
  thread_local Image scratch;
  thread_local std::vector<double> alone, other;
  const int w = width_, h = height_;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (!objects[k].watched) continue;
    Sight s;
    s.object = k;
    // With nothing else drawn, the composed frame is its footprint.
    const bool only = objects.size() == 1;
    if (!only) draw_alone(view(objects[k].root_to_object), objects[k], scratch, alone);
    const std::vector<double>& mine = only ? composed : alone;
    // Flat comparisons against +inf, which the compiler vectorizes: this runs
    // on every frame (a nested loop testing for the border cost 60 us of a
    // 0.86 ms paint render); the border is then walked on its own.
    constexpr double kNone = std::numeric_limits<double>::infinity();
    const double* const d = mine.data();
    long pixels = 0;
    for (std::size_t p = 0; p < mine.size(); ++p) pixels += d[p] < kNone;
    s.pixels = pixels;
    auto at = [&](int row, int col) { return d[static_cast<std::size_t>(row) * w + col] < kNone; };
    for (int col = 0; col < w; ++col) s.on_border += at(0, col) + (h > 1 && at(h - 1, col));
    for (int row = 1; row + 1 < h; ++row) s.on_border += at(row, 0) + (w > 1 && at(row, w - 1));
    for (std::size_t j = 0; j < objects.size() && !only; ++j) {
      if (j == k) continue;
      draw_alone(view(objects[j].root_to_object), objects[j], scratch, other);
      long covered = 0;
      for (std::size_t p = 0; p < mine.size(); ++p) covered += d[p] < kNone && other[p] < d[p];
      if (covered > 0) s.hidden_by.emplace_back(j, covered);
    }
    out.push_back(std::move(s));
  }
  return out;
}

Image VirtualCamera::render(std::span<const DrawnObject> objects, std::mt19937_64& noise_rng,
                            std::vector<Sight>* sights_out) const {
  Image img;
  img.width = width_;
  img.height = height_;
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  img.rgb.resize(pixels * 3);
  const std::uint8_t b0 = background[0], b1 = background[1], b2 = background[2];
  std::uint8_t* const rgb = img.rgb.data();
  for (std::size_t p = 0; p < pixels; ++p) rgb[p * 3] = b0, rgb[p * 3 + 1] = b1, rgb[p * 3 + 2] = b2;
  // Per thread and reused, not a fresh 600 kB a frame.
  thread_local std::vector<double> depth;
  depth.assign(pixels, std::numeric_limits<double>::infinity());
  // One draw from the generator per frame, before the objects: the noise of
  // frame k depends only on the seed and k.
  std::uint64_t state = noise_rng() | 1;  // never 0: xorshift would stay there
  for (const DrawnObject& o : objects) o.object->draw(view(o.root_to_object), o.state, img, depth);
  if (sights_out) *sights_out = sights(objects, depth);
  if (noise_table_.empty()) return img;
  const int* const noise = noise_table_.data();  // a local: image bytes may alias members
  for (std::size_t p = 0; p < pixels; ++p) {
    std::uint8_t* px = rgb + p * 3;
    const std::uint64_t bits = next(state);  // 16 bits for each channel
    for (int k = 0; k < 3; ++k) {
      const int offset = noise[(bits >> (16 * k)) & (kNoiseTable - 1)];
      px[k] = static_cast<std::uint8_t>(std::clamp(px[k] + offset, 0, 255));
    }
  }
  return img;
}

}  // namespace cgda::sim
