// Contact you can trust: for every object type that takes contact, the
// force on a tool pressed straight into it grows with depth and never
// changes sign (a box through its whole thickness, where the
// elastic-foundation mesh it replaced flipped), a box's face presses as a
// half-space of its material and as Hertz's law says, the arm feels what
// a press gives, and configs/worlds/README.md's force tables are what the
// simulator gives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "cgda/config.h"
#include "cgda/error.h"
#include "cgda/plugin.h"
#include "arm_pose.h"
#include "simbody_simulator.h"

namespace cgda::sim {
namespace {

using test::arm;
using test::kDeg;
const std::filesystem::path kRepo = CGDA_SOURCE_DIR;
const std::filesystem::path kUrdf = kRepo / "configs/teo/teo.urdf";
const std::filesystem::path kIronWorld = kRepo / "configs/worlds/iron.toml";
const std::filesystem::path kTableWorld = kRepo / "tests/data/probe/table-world.toml";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<double> range(double start, double stop, double step) {
  std::vector<double> out;
  for (int i = 0; start + i * step <= stop + 1e-12; ++i) out.push_back(start + i * step);
  return out;
}

// The object types that take contact: those that declare the contact
// material keys (contact_material.h).
std::set<std::string> contact_types() {
  std::set<std::string> out;
  for (const auto& p : PluginLoader({std::filesystem::path(CGDA_PLUGIN_DIR)}).list()) {
    if (p.info.kind != PluginKind::world_object) continue;
    for (const auto& k : p.description.keys)
      if (k.name == "stiffness_pa") out.insert(p.name);
  }
  return out;
}

// Every object of the two test worlds that a press takes (fixed to the
// world, with a contact shape), with how deep to press it: a box its whole
// thickness, the rest 50 mm.
struct Pressed {
  std::filesystem::path world;
  std::string object;
  double deepest = 0.05;
};
std::vector<Pressed> pressed_objects() {
  std::vector<Pressed> out;
  for (const auto& world : {kIronWorld, kTableWorld}) {
    const SimbodySimulator sim(kUrdf, world);
    for (const auto& e : sim.world().objects) {
      const auto surfaces = e.object->contact_surfaces();
      if (!e.link.empty() || surfaces.empty()) continue;
      Pressed p{world, e.name};
      if (surfaces.front().shape == ContactSurface::Shape::box) p.deepest = 2 * surfaces.front().half_extents_m.z();
      out.push_back(p);
    }
  }
  return out;
}

TEST(SimbodyContact, EveryContactTypeGrowsWithDepthAndNeverChangesSign) {
  std::set<std::string> seen;
  for (const Pressed& p : pressed_objects()) {
    SCOPED_TRACE(p.world.filename().string() + ": " + p.object);
    const SimbodySimulator sim(kUrdf, p.world);
    const auto press = sim.press(p.object, range(0, p.deepest, 0.001));
    seen.insert(press.type);
    ASSERT_EQ(press.samples.size(), static_cast<std::size_t>(std::lround(p.deepest / 0.001)) + 1);
    EXPECT_NEAR(press.samples.front().normal_n, 0.0, 1e-9);  // touching, not pressed
    for (std::size_t k = 1; k < press.samples.size(); ++k) {
      const auto& s = press.samples[k];
      // Straight along the normal, out of the object, and more so deeper.
      EXPECT_GT(s.normal_n, press.samples[k - 1].normal_n) << "at " << s.depth_m * 1e3 << " mm";
      EXPECT_LT((s.force_n - s.normal_n * press.normal).norm(), 1e-9 * s.normal_n) << "at " << s.depth_m * 1e3 << " mm";
    }
    std::printf("%s (%s): %.3f N at 5 mm, %.3f N at %.0f mm\n", p.object.c_str(), press.type.c_str(),
                press.samples[5].normal_n, press.samples.back().normal_n, p.deepest * 1e3);
  }
  // No contact type escapes this test (nor README's tables, below).
  for (const std::string& type : contact_types())
    EXPECT_TRUE(seen.count(type)) << "object type '" << type << "' takes contact but no test world presses it: add "
                                  << "one to " << kTableWorld.string();
}

// The law every contact follows (Simbody's HertzCircular): a sphere of
// radius r pressed x into a flat face of the same material, E the two
// stiffnesses in series by their 2/3 powers.
double hertz(double stiffness_a, double stiffness_b, double r, double x) {
  const double ka = std::pow(stiffness_a, 2.0 / 3), kb = std::pow(stiffness_b, 2.0 / 3);
  const double e = std::pow(ka * kb / (ka + kb), 1.5);
  return 4.0 / 3 * e * std::sqrt(r) * std::pow(x, 1.5);
}

TEST(SimbodyContact, ABoxFacePressesAsAHalfSpaceOfItsMaterialAndAsHertzSays) {
  const SimbodySimulator iron(kUrdf, kIronWorld), table(kUrdf, kTableWorld);
  const auto depths = range(0, 0.05, 0.0025);
  const auto board = iron.press("board", depths), box = table.press("table", depths);
  ASSERT_EQ(board.tool_radius_m, box.tool_radius_m);
  for (std::size_t k = 0; k < depths.size(); ++k) {
    const double law = hertz(1e6, 1e6, box.tool_radius_m, depths[k]);  // both worlds' board/table and sole: 1e6 Pa
    EXPECT_NEAR(box.samples[k].normal_n, board.samples[k].normal_n, 1e-9 * law + 1e-12);
    EXPECT_NEAR(box.samples[k].normal_n, law, 1e-9 * law + 1e-12) << "at " << depths[k] * 1e3 << " mm";
  }
}

// The table lowered under the iron's pressing posture so that the sole
// sinks 2 .. 45 mm into it (of its 50 mm: past the middle, where the mesh
// flipped): the wrist sensor reads, less its offset, minus what a press to
// that depth gives, pushing the hand up all the way.
TEST(SimbodyContact, TheArmFeelsWhatAPressToTheSameDepthGives) {
  const std::string text = read(kTableWorld);
  const std::string table_at = "xyz = [0.35, -0.45, -0.165]";
  ASSERT_NE(text.find(table_at), std::string::npos);
  const SimbodySimulator probe(kUrdf, kTableWorld);
  const std::vector<double> q = arm(probe, -15, -23, 26);  // the iron's pressing posture, over the table
  const WorldObjectEntry* sole = nullptr;
  for (const auto& e : probe.world().objects)
    if (e.name == "sole") sole = &e;
  ASSERT_NE(sole, nullptr);
  const double r = sole->object->contact_surfaces().front().radius_m;
  const double bottom = probe.model().chain(sole->link, sole->pose, Eigen::Isometry3d::Identity()).position(q).z() - r;
  double previous = 0;
  for (double depth : {0.002, 0.01, 0.02, 0.03, 0.04, 0.045}) {
    SCOPED_TRACE(fmt::format("{} mm", depth * 1e3));
    std::string lowered = text;
    lowered.replace(lowered.find(table_at), table_at.size(),
                    fmt::format("xyz = [0.35, -0.45, {:.9f}]", bottom + depth - 0.025));
    const auto file = std::filesystem::temp_directory_path() / fmt::format("cgda_contact_test_{}.toml", ::getpid());
    std::ofstream(file) << lowered;
    SimbodySimulator sim(kUrdf, file);
    sim.move(q);
    const Wrench w = sim.wrench();
    const double pressed = sim.press("table", std::vector<double>{depth}).samples.front().normal_n;
    EXPECT_GT(pressed, 0.0);
    EXPECT_NEAR(w[2] - sim.world().sensor->force_offset.z(), -pressed, 1e-6 * pressed);
    EXPECT_NEAR(w[0], 0.0, 1e-9 * pressed);
    EXPECT_NEAR(w[1], 0.0, 1e-9 * pressed);
    EXPECT_GT(pressed, previous);
    previous = pressed;
    std::filesystem::remove(file);
  }
}

TEST(SimbodyContact, ABoxThatCouldMeetAHalfSpaceIsRefused) {
  const auto file = std::filesystem::temp_directory_path() / fmt::format("cgda_contact_box_{}.toml", ::getpid());
  std::ofstream(file) << "[tool]\nlink = \"r_wrist_pitch_link\"\n"
                         "[[objects]]\ntype = \"compliant_surface\"\nname = \"board\"\nxyz = [0.0, 0.0, -0.14]\n"
                         "[[objects]]\ntype = \"rigid_box\"\nname = \"block\"\nlink = \"r_wrist_pitch_link\"\n"
                         "size_m = [0.05, 0.05, 0.05]\n";
  std::string message;
  try {
    SimbodySimulator sim(kUrdf, file);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("object 'block' (rigid_box) has a box"), std::string::npos) << message;
  EXPECT_NE(message.find("'board' (compliant_surface)"), std::string::npos) << message;
  EXPECT_NE(message.find("a box meets spheres only"), std::string::npos) << message;
  std::filesystem::remove(file);
}

// configs/worlds/README.md's force tables: each a block
//   <!-- cgda-probe --config CONFIG --press OBJECT --depths A:B:C -->
//   ...the tool's output...
//   <!-- end -->
// whose rows must be what the simulator gives (to the table's 3 decimals),
// one for every contact type.
TEST(SimbodyContact, TheForceTablesInTheWorldsReadmeAreWhatTheSimulatorGives) {
  const std::string readme = read(kRepo / "configs/worlds/README.md");
  const std::regex block(R"(<!-- cgda-probe --config (\S+) --press (\S+) --depths (\S+):(\S+):(\S+) -->\n([\s\S]*?)<!-- end -->)");
  const std::regex row(R"(\| (-?[0-9.]+) \| (-?[0-9.]+) \|)");
  std::set<std::string> types;
  int blocks = 0;
  for (std::sregex_iterator it(readme.begin(), readme.end(), block), stop; it != stop; ++it, ++blocks) {
    const std::smatch& m = *it;
    SCOPED_TRACE(m[0].str().substr(0, m[0].str().find('\n')));
    const Config simulator = Config::load(kRepo / m[1].str()).section("simulator");
    const SimbodySimulator sim(simulator.get_path("model"), simulator.get_path("world"), false);
    const auto depths = range(std::stod(m[3]), std::stod(m[4]), std::stod(m[5]));
    const auto press = sim.press(m[2].str(), depths);
    types.insert(press.type);
    const std::string table = m[6].str();
    std::vector<std::pair<double, double>> rows;
    for (std::sregex_iterator r(table.begin(), table.end(), row), end; r != end; ++r)
      rows.emplace_back(std::stod((*r)[1]), std::stod((*r)[2]));
    ASSERT_EQ(rows.size(), depths.size()) << table;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_NEAR(rows[k].first, depths[k] * 1e3, 0.05);
      EXPECT_NEAR(rows[k].second, press.samples[k].normal_n, 0.0005 + 1e-9 * std::abs(rows[k].second))
          << "at " << rows[k].first << " mm";
    }
  }
  EXPECT_GE(blocks, 1) << "configs/worlds/README.md has no force table";
  for (const std::string& type : contact_types())
    EXPECT_TRUE(types.count(type)) << "configs/worlds/README.md has no force table of object type '" << type << "'";
}

}  // namespace
}  // namespace cgda::sim
