// arm_cover() and ray_hit() (cgda/scene.h) against geometry computed by
// hand: distances to each shape kind, and the share of a wall a capsule
// hides from a camera, from the areas of their silhouettes.
#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "cgda/scene.h"

namespace cgda {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();

SceneShape shape(SceneShape::Kind kind, const Eigen::Vector3d& at, const Eigen::Vector3d& half = Eigen::Vector3d::Zero(),
                 double radius = 0) {
  SceneShape s;
  s.kind = kind;
  s.pose = Eigen::Translation3d(at);
  s.half_extents = half;
  s.radius = radius;
  return s;
}

SceneShape ball(const Eigen::Vector3d& at, double radius) {
  return shape(SceneShape::Kind::sphere, at, Eigen::Vector3d::Zero(), radius);
}

TEST(RayHit, MeetsEachShapeWhereItsSurfaceIs) {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  // A box 2 m ahead, 0.2 m deep: its near face.
  EXPECT_NEAR(ray_hit(shape(SceneShape::Kind::box, {2, 0, 0}, {0.1, 0.5, 0.5}), o, kX), 1.9, 1e-12);
  // From inside, where the ray leaves it.
  EXPECT_NEAR(ray_hit(shape(SceneShape::Kind::box, {0, 0, 0}, {0.3, 0.5, 0.5}), o, kX), 0.3, 1e-12);
  EXPECT_NEAR(ray_hit(ball({3, 0, 0}, 0.25), o, kX), 2.75, 1e-12);
  // A ray 0.2 m off a sphere of 0.25 m meets it at 3 - sqrt(0.25^2 - 0.2^2).
  EXPECT_NEAR(ray_hit(ball({3, 0.2, 0}, 0.25), o, kX), 3 - 0.15, 1e-12);
  EXPECT_EQ(ray_hit(ball({3, 0.3, 0}, 0.25), o, kX), kInf);
  EXPECT_EQ(ray_hit(ball({-3, 0, 0}, 0.25), o, kX), kInf);  // behind

  // A rectangle (plane or cells) in its xy plane, turned to face the ray.
  SceneShape wall = shape(SceneShape::Kind::cells, {2, 0, 0}, {0.5, 0.4, 0});
  wall.pose.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));  // local z along +x, x along -z
  EXPECT_NEAR(ray_hit(wall, o, kX), 2.0, 1e-12);
  // 2 m ahead and 0.45 m up is inside its 0.5 m half-width along root z
  // (its local x), 0.45 m to the side is outside its 0.4 m (local y).
  EXPECT_NEAR(ray_hit(wall, o, Eigen::Vector3d(2, 0, 0.45).normalized()), std::hypot(2.0, 0.45), 1e-12);
  EXPECT_EQ(ray_hit(wall, o, Eigen::Vector3d(2, 0.45, 0).normalized()), kInf);
  wall.kind = SceneShape::Kind::plane;
  EXPECT_NEAR(ray_hit(wall, o, kX), 2.0, 1e-12);

  // A cylinder along root y (its local z turned onto y): its side, and its cap end-on.
  SceneShape rod = shape(SceneShape::Kind::cylinder, {2, 0, 0}, {0, 0, 0.3}, 0.1);
  rod.pose.rotate(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(ray_hit(rod, o, kX), 1.9, 1e-12);
  EXPECT_EQ(ray_hit(rod, o, Eigen::Vector3d(2, 0.35, 0).normalized()), kInf);  // past its end
  EXPECT_NEAR(ray_hit(rod, Eigen::Vector3d(2, -1, 0.05), Eigen::Vector3d::UnitY()), 0.7, 1e-12);  // its cap at y = -0.3

  // A capsule along y: its side, its end spheres, and a point capsule.
  const SceneLink link{"l", {1, -0.2, 0}, {1, 0.2, 0}, 0.05};
  EXPECT_NEAR(ray_hit(link, o, kX), 0.95, 1e-12);
  EXPECT_NEAR(ray_hit(link, Eigen::Vector3d(0, 0.2, 0.03), kX), 1 - 0.04, 1e-12);  // the end sphere at y = 0.2
  EXPECT_NEAR(ray_hit(link, Eigen::Vector3d(1, -1, 0), Eigen::Vector3d::UnitY()), 0.75, 1e-12);  // end-on
  EXPECT_EQ(ray_hit(link, Eigen::Vector3d(0, 0.26, 0), kX), kInf);
  EXPECT_EQ(ray_hit(link, Eigen::Vector3d(0, 0, 0.06), kX), kInf);
  const SceneLink point{"p", {1, 0, 0}, {1, 0, 0}, 0.05};
  EXPECT_NEAR(ray_hit(point, o, kX), 0.95, 1e-12);
}

// A camera at the origin looking along root +x (OpenCV axes: z forward, x
// right = root -y, y down = root -z), 90 deg wide, and a 1 m x 1 m wall
// 2 m ahead facing it.
Scene wall_scene() {
  Scene s;
  s.has_camera = true;
  s.camera.width = 400;
  s.camera.height = 400;
  s.camera.fx = 200;  // tan(45 deg) = 200 / 200
  s.camera.cx = 200;
  s.camera.cy = 200;
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  s.camera.pose.linear() = r;
  SceneObject wall;
  wall.name = "wall";
  wall.watched = true;
  SceneShape cells = shape(SceneShape::Kind::cells, {2, 0, 0}, {0.5, 0.5, 0});
  cells.pose.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  wall.shapes.push_back(cells);
  s.objects.push_back(wall);
  return s;
}

TEST(ArmCover, IsTheShareOfTheWallsSilhouetteThatTheLinksHide) {
  Scene s = wall_scene();
  std::vector<ArmCover> c = arm_cover(s, 2);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].object, "wall");
  // The wall spans 100 x 100 pixels (1 m at 2 m, fx 200): 50 x 50 rays at stride 2.
  EXPECT_NEAR(static_cast<double>(c[0].pixels), 2500, 110);
  EXPECT_EQ(c[0].covered, 0);

  // A capsule half-way, across the wall: seen from the camera it is twice
  // as large on the wall, a 0.4 m x 0.1 m band with half-discs of 0.1 m at
  // its ends: (0.4 * 0.2 + pi * 0.1^2) of the wall's 1 m^2.
  s.links.push_back({"forearm", {1, -0.1, 0}, {1, 0.1, 0}, 0.05});
  c = arm_cover(s, 2);
  const double expected = 0.4 * 0.2 + std::numbers::pi * 0.01;
  EXPECT_NEAR(c[0].fraction(), expected, 0.015);
  ASSERT_EQ(c[0].by_link.size(), 1u);
  EXPECT_EQ(c[0].by_link[0].first, "forearm");
  EXPECT_EQ(c[0].by_link[0].second, c[0].covered);

  // A <visual> box nearer still takes the rays it meets, under its link's
  // name. A 0.1 m cube whose near face is 0.45 m away hides a square of
  // side 0.1 * 2 / 0.45 m of the wall. It covers the capsule's band (0.2 m
  // high, out to 0.2 m each side) and a strip of its end half-discs, which
  // leave the rest: their area beyond |y| = 0.1 / 0.45, about 2 x 0.0113.
  s.visuals.push_back(shape(SceneShape::Kind::box, {0.5, 0, 0}, {0.05, 0.05, 0.05}));
  s.visual_links.push_back("hand");
  c = arm_cover(s, 2);
  ASSERT_EQ(c[0].by_link.size(), 2u);
  EXPECT_EQ(c[0].by_link[0].first, "hand");  // most first
  const double square = std::pow(0.1 * 2 / 0.45, 2);
  EXPECT_NEAR(static_cast<double>(c[0].by_link[0].second) / static_cast<double>(c[0].pixels), square, 0.015);
  EXPECT_NEAR(c[0].fraction(), square + 2 * 0.0113, 0.015);

  // Behind the wall, or beside the camera's view of it, a link hides nothing.
  s.visuals.clear();
  s.visual_links.clear();
  s.links = {{"behind", {2.5, -0.1, 0}, {2.5, 0.1, 0}, 0.05}, {"aside", {1, 0.6, 0}, {1, 0.8, 0}, 0.05}};
  c = arm_cover(s, 2);
  EXPECT_EQ(c[0].covered, 0);
  EXPECT_GT(c[0].pixels, 2000);
}

TEST(ArmCover, OnlyWatchedObjectsAndOnlyWithACamera) {
  Scene s = wall_scene();
  s.links.push_back({"forearm", {1, -0.1, 0}, {1, 0.1, 0}, 0.05});
  s.objects[0].watched = false;
  EXPECT_TRUE(arm_cover(s).empty());
  s.objects[0].watched = true;
  s.has_camera = false;
  EXPECT_TRUE(arm_cover(s).empty());
  s.has_camera = true;
  EXPECT_TRUE(arm_cover(s, 0).empty());
  // The default stride sees the same share to within its coarser grid.
  EXPECT_NEAR(arm_cover(s)[0].fraction(), arm_cover(s, 1)[0].fraction(), 0.02);
}

}  // namespace
}  // namespace cgda
