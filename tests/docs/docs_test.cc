// The references in docs/ cannot drift from the code:
// - docs/config.md holds, for every reference plugin, the table of its
//   declared keys exactly as `cgda-host --describe NAME --markdown` prints
//   it (PluginDescription);
// - every key the reference plugins ask for (cgda-host --check --list-keys
//   over configs that together load every reference plugin and reach every
//   optional key) is declared by the plugin that asked, with the same type
//   and default, and the other keys (the host's, world files', and the
//   contents of tables a plugin declares as a whole, e.g. [robot.simulator])
//   are listed in docs/config.md's other tables, with their types and
//   defaults;
// - the keys cgda-world asks for (cgda-world --check --list-keys on the
//   shipped world configs) are the "## cgda-world" section's, and no other;
// - docs/cli.md names every option of every tool's --help.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cgda/host.h"
#include "cgda/plugin.h"
#include "test_files.h"

namespace {

namespace fs = std::filesystem;

const fs::path kBin = fs::path(CGDA_BINARY_DIR) / "bin";
const fs::path kRepo = fs::path(CGDA_SOURCE_DIR);
// DDS domain of the teo robot's (failing) connection attempt; tests/dds owns 100..149 and 170..199.
constexpr int kTeoDomain = 160;
// ... and of the ros2 robot's participant (plugins/ros2 owns 60..69; it never connects on --check).
constexpr int kRos2Domain = 69;

void write(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << file;
}

// A TOML basic string.
std::string quote_toml(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

using Result = cgda::test::CommandResult;

Result run(const std::vector<std::string>& args, const fs::path& tmp) {
  std::string cmd;
  for (const auto& a : args) cmd += cgda::test::shell_quote(a) + " ";
  return cgda::test::run_command(cmd, tmp);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// `text` -> text; nullopt when the cell does not start with a code span.
std::optional<std::string> leading_code(const std::string& cell) {
  if (cell.empty() || cell[0] != '`') return std::nullopt;
  const auto end = cell.find('`', 1);
  if (end == std::string::npos) return std::nullopt;
  return cell.substr(1, end - 1);
}

// A run config's text without some of its tables ([NAME], [NAME.x], [[NAME]]).
std::string without_tables(const std::string& toml, const std::set<std::string>& names) {
  std::string out;
  bool skip = false;
  for (const auto& line : split(toml, '\n')) {
    if (!line.empty() && line[0] == '[') {
      std::string name = line.substr(line.find_first_not_of('['));
      name = name.substr(0, name.find_first_of("].")), skip = names.count(name) > 0;
    }
    if (!skip) out += line + "\n";
  }
  return out;
}

// One key as the code asks for it (from --list-keys) or as the doc lists it.
struct Key {
  std::string space;  // "run" (a run config), "world" (a simbody world file) or "cgda-world" (its config)
  std::string key, type;
  std::optional<std::string> default_value;
  bool operator<(const Key& o) const {
    return std::tie(space, key, type, default_value) < std::tie(o.space, o.key, o.type, o.default_value);
  }
};

std::string show(const Key& k) {
  return (k.space == "world" ? "world file: " : k.space == "cgda-world" ? "cgda-world: " : "") + k.key + "  (" + k.type + ", default " +
         k.default_value.value_or("none") + ")";
}

// The run configs: the shipped ones, plus variants written here that reach
// the optional keys (interventions of every kind, the [dds] and [plugins]
// tables, the other optimizer, demonstrations instead of a model, the teo
// robot: it waits for a robot only at first use, so --check passes without
// one; and the dds_robot robot, teo without TEO's defaults). Each entry: the
// arguments after cgda-host.
struct Check {
  std::vector<std::string> args;
};

std::vector<Check> write_configs(const fs::path& configs) {
  const std::string paint = cgda::test::read_file(configs / "paint.toml");
  // [dds.security] wants its files to exist (cgda-host --check makes no participant of [dds]).
  fs::create_directories(configs / "security");
  for (const char* f : {"ca.cert.pem", "host.cert.pem", "host.key.pem", "governance.p7s", "host.permissions.p7s"})
    write(configs / "security" / f, "placeholder\n");
  write(configs / "worlds" / "paint-keys.toml", "extends = \"paint.toml\"\n[tool]\nrpy_deg = [0.0, 0.0, 0.0]\n");
  // A crate well away from the arm: the iron world with every object type.
  write(configs / "worlds" / "iron-keys.toml",
        "extends = \"iron.toml\"\n[tool]\nrpy_deg = [0.0, 0.0, 0.0]\n[sensor]\nrpy_deg = [0.0, 0.0, 0.0]\n"
        "[plugins]\npaths = []\n"
        "[[objects]]\ntype = \"rigid_box\"\nname = \"crate\"\nxyz = [2.0, 0.0, 0.5]\nrpy_deg = [0.0, 0.0, 0.0]\n"
        "size_m = [0.2, 0.2, 0.2]\ncolour = [140, 100, 60]\n");
  const std::string dds_keys =
      "domain = 0\nname = \"cgda\"\ninterfaces = []\npeers = []\nmax_initial_peers_range = 32\n"
      "shm_segment_bytes = 8388608\nannouncement_period_s = 0.5\nprofile = \"\"\n";
  write(configs / "paint-keys.toml",
        "extends = \"paint.toml\"\n"
        "[plugins]\npaths = []\n"
        "[run]\nprogress = [\"painted_percent\"]\ndivergence_warn = [3.0]\n"
        "[dds]\n" + dds_keys +
        "[dds.security]\ndir = \"security\"\nidentity = \"host\"\nidentity_ca = \"security/ca.cert.pem\"\n"
        "identity_certificate = \"security/host.cert.pem\"\nprivate_key = \"security/host.key.pem\"\n"
        "permissions_ca = \"security/ca.cert.pem\"\ngovernance = \"security/governance.p7s\"\n"
        "permissions = \"security/host.permissions.p7s\"\n"
        "[simulator]\nworld = \"worlds/paint-keys.toml\"\ncheck_reach = true\n"
        "[robot]\nplugin_paths = []\n"
        "[robot.simulator]\nworld = \"worlds/paint-keys.toml\"\n"
        "[optimizer.sst]\ncrossovers = [\"sbx\", \"blx_alpha\"]\n"
        "[strategy.oet]\nwindow = 2\nmax_move_deg = 10.0\n"
        "[[robot.interventions]]\nafter_step = 4\nwhat = \"paint_cells\"\ncells = [0]\n"
        "[[robot.interventions]]\nat_time_s = 1000.0\nwhat = \"clean_cells\"\ncells = [0]\n"
        "[[robot.interventions]]\nafter_step = 1000\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\n"
        "delta_deg = 1.0\n");
  write(configs / "iron-keys.toml",
        "extends = \"iron.toml\"\n"
        "[simulator]\nworld = \"worlds/iron-keys.toml\"\n"
        "[robot.simulator]\nworld = \"worlds/iron-keys.toml\"\n"
        "[[robot.interventions]]\nafter_step = 1000\nwhat = \"move_board\"\ndz = 0.0\n");
  write(configs / "paint-de.toml", without_tables(paint, {"optimizer"}) +
                                       "[optimizer]\nplugin = \"de\"\npopulation = 20\ndifferential_weight = 0.5\n"
                                       "crossover_probability = 0.9\n");
  write(configs / "paint-sources.toml",
        without_tables(paint, {"action"}) + "[action]\nname = \"paint\"\nsources = [\"paint/paintSquaresOnScreen/*.csv:2\"]\n"
                                            "t_min_s = 10\ndata_dir = " + quote_toml(CGDA_SHARED_DIR "/datasets/icra2018") +
            "\nscales = [1.0]\ndtw = \"independent\"\n");
  write(configs / "paint-teo-keys.toml",
        without_tables(paint, {"robot"}) +
            "[robot]\nplugin = \"teo\"\nname = \"teo\"\nmax_velocity = 1.0\ncommand_period_s = 0.02\ntolerance = 0.005\n"
            "settle_timeout_s = 5\nstale_after_s = 0.5\nstartup_timeout_s = 0.001\ncamera = \"camera\"\nwrench = \"\"\n"
            "limits_csv = " + quote_toml(CGDA_SHARED_DIR "/models/teo/joint_limits.csv") + "\n"
            "[robot.dds]\n" + std::string(dds_keys).replace(0, 10, "domain = " + std::to_string(kTeoDomain) + "\n") +
            "[[robot.parts]]\nname = \"rightArm\"\n"
            "joints = [\"r_shoulder_pitch\", \"r_shoulder_roll\", \"r_shoulder_yaw\", \"r_elbow_pitch\"]\n"
            "lower = [-0.78, -1.22, -0.17, -0.17]\nupper = [1.22, 0.26, 1.30, 1.74]\n"
            "[[robot.parts]]\nname = \"rightWrist\"\njoints = [\"r_wrist_yaw\", \"r_wrist_pitch\"]\n");
  // The generic robot over the same topics: teo's keys, its name required.
  write(configs / "paint-dds-robot.toml",
        without_tables(paint, {"robot"}) +
            "[robot]\nplugin = \"dds_robot\"\nname = \"teo\"\ncamera = \"camera\"\nstartup_timeout_s = 0.001\n"
            "model = \"teo/teo.urdf\"\n"
            "[robot.dds]\ndomain = " + std::to_string(kTeoDomain) + "\n"
            "[[robot.parts]]\nname = \"rightArm\"\n"
            "joints = [\"r_shoulder_pitch\", \"r_shoulder_roll\", \"r_shoulder_yaw\", \"r_elbow_pitch\", \"r_wrist_yaw\", "
            "\"r_wrist_pitch\"]\n");

  // The ros2 robot (plugins/ros2), every key: it too waits for the robot
  // only at first use.
  write(configs / "reach-ros2-keys.toml",
        "extends = \"reach-ros2.toml\"\n"
        "[robot]\njoints = [\"r_shoulder_pitch\", \"r_shoulder_roll\", \"r_shoulder_yaw\", \"r_elbow_pitch\", "
        "\"r_wrist_yaw\", \"r_wrist_pitch\", \"waist_yaw\", \"waist_pitch\"]\n"
        "lower = [-0.78, -1.22, -0.17, -0.17, -1.57, -0.17, -1.03, -1.57]\n"
        "upper = [1.22, 0.26, 1.30, 1.74, 1.57, 1.74, 0.80, 0.17]\n"
        "wrench_topic = \"/ft_sensor/wrench\"\nimage_topic = \"/camera/image_raw\"\nstartup_timeout_s = 0.001\n"
        "[robot.dds]\n" + std::string(dds_keys).replace(0, 10, "domain = " + std::to_string(kRos2Domain) + "\n"));

  const std::string p = (configs / "paint.toml").string();
  std::vector<Check> checks = {
      {{"--config", (configs / "paint-keys.toml").string()}},
      {{"--config", (configs / "iron-keys.toml").string(), "--set", "features[0].world=worlds/iron-keys.toml", "--set",
        "features[0].link=r_wrist_pitch_link", "--set", "features[0].xyz=[0.0, 0.0, -0.12]", "--set",
        "features[0].rpy_deg=[0.0, 0.0, 0.0]", "--set", "features[0].root_offset_xyz=[0.0, 0.0, 0.0]"}},
      {{"--config", p, "--set", "strategy.plugin=fte"}},
      {{"--config", p, "--set", "strategy.plugin=ie"}},
      {{"--config", p, "--set", "strategy.plugin=iet"}},
      {{"--config", (configs / "paint-de.toml").string()}},
      {{"--config", (configs / "paint-sources.toml").string()}},
      {{"--config", (configs / "paint-teo-keys.toml").string()}},
      {{"--config", (configs / "paint-dds-robot.toml").string()}},
      {{"--config", (configs / "reach-ros2-keys.toml").string()}},
      // The geometric baseline (plugins/gmr), its demonstrations read in place.
      {{"--config", (configs / "paint-gmr.toml").string(), "--set",
        "strategy.gmr.data_dir=" + (fs::path(CGDA_SHARED_DIR) / "datasets" / "icra2018").string()}},
  };
  return checks;
}

// A block of docs/config.md made by `cgda-host --describe NAME --markdown`.
const std::string kBlockStart = "<!-- cgda-host --describe ";
const std::string kBlockEnd = "<!-- end -->";

// The keys in the hand-written tables of docs/config.md (not in a plugin's
// block): rows "| `key` | `type` | default | meaning |"; a "## World files"
// section holds the world file's keys.
std::vector<Key> documented_keys(const std::string& doc, std::vector<std::string>* errors) {
  std::vector<Key> out;
  std::string space = "run";
  int line_no = 0;
  bool in_block = false;
  for (const auto& line : split(doc, '\n')) {
    ++line_no;
    if (line.rfind(kBlockStart, 0) == 0) in_block = true;
    if (line.rfind(kBlockEnd, 0) == 0) in_block = false;
    if (in_block) continue;
    if (line.rfind("## ", 0) == 0)
      space = line.find("World file") != std::string::npos ? "world"
              : line.find("cgda-world") != std::string::npos ? "cgda-world"
                                                              : "run";
    if (line.rfind("| `", 0) != 0) continue;
    auto cells = split(line.substr(1), '|');
    for (auto& c : cells) c = trim(c);
    const auto key = leading_code(cells.size() > 0 ? cells[0] : "");
    const auto type = leading_code(cells.size() > 1 ? cells[1] : "");
    if (cells.size() < 4 || !key || !type) {
      errors->push_back("docs/config.md:" + std::to_string(line_no) +
                        ": expected | `key` | `type` | default | meaning |, found: " + line);
      continue;
    }
    out.push_back({space, *key, *type, leading_code(cells[2])});
  }
  return out;
}

// "features[2].plugin" -> "features[].plugin".
std::string fold(const std::string& path) {
  return std::regex_replace(path, std::regex(R"(\[[0-9]+\])"), "[]");
}

// The declared type a type of --list-keys stands for ("integer in [1, 256]"
// -> integer, "one of a, b" -> string).
std::string base_type(const std::string& asked) {
  if (asked.rfind("one of ", 0) == 0) return "string";
  return asked.substr(0, asked.find(' '));
}

// Whether the host reads `rest` of plugin table `table` itself (cgda::host_table_keys).
bool is_host_key(const std::string& table, const std::string& rest) {
  static const std::map<std::string, cgda::PluginKind> kinds{{"features[]", cgda::PluginKind::feature},
                                                             {"simulator", cgda::PluginKind::simulator},
                                                             {"robot", cgda::PluginKind::robot},
                                                             {"optimizer", cgda::PluginKind::optimizer},
                                                             {"strategy", cgda::PluginKind::strategy}};
  const auto it = kinds.find(table);
  if (it == kinds.end()) return false;
  const auto& own = cgda::host_table_keys(it->second);
  return std::find(own.begin(), own.end(), rest) != own.end();
}

// Whether `key`, asked by the code, lies in the table of a plugin of the
// check (`at_table`), and so must be one of its declared keys (reported in
// `errors` when it is not, or when its type or default differ). A key inside
// a table the plugin declares as a whole (type table or tables, e.g. the
// simulated robot's `simulator`) is not: the doc lists those by hand.
bool declared_by_plugin(const Key& key, const std::map<std::string, std::set<std::string>>& at_table,
                        const std::map<std::string, cgda::PluginDescription>& declared,
                        std::vector<std::string>* errors) {
  for (const auto& [table, names] : at_table) {
    if (key.key.rfind(table + ".", 0) != 0 || key.key == table + ".plugin") continue;
    const std::string rest = key.key.substr(table.size() + 1);
    // The host's own keys of the table ([[features]]'s mind, [optimizer]'s threads).
    if (is_host_key(table, rest)) continue;
    for (const auto& name : names) {
      auto it = declared.find(name);
      if (it == declared.end()) continue;
      // A key of the plugin's own sub-table ([strategy.oet]) is its key too.
      const std::string own = rest.rfind(name + ".", 0) == 0 ? rest.substr(name.size() + 1) : rest;
      for (const std::string& k : {own, rest}) {
        const cgda::KeySpec* spec = cgda::find_key(it->second, k);
        if (!spec) continue;
        if (spec->type != base_type(key.type))
          errors->push_back("plugin '" + name + "' declares '" + k + "' as " + spec->type + ", the code reads " +
                            key.type);
        if (key.default_value && !spec->default_value.empty() && *key.default_value != spec->default_value)
          errors->push_back("plugin '" + name + "' declares '" + k + "' with default " + spec->default_value +
                            ", the code's is " + *key.default_value);
        return true;
      }
      const std::string top = own.substr(0, own.find_first_of(".["));
      if (const cgda::KeySpec* spec = cgda::find_key(it->second, top);
          top != own && spec && (spec->type == "table" || spec->type == "tables"))
        return false;
    }
    std::string plugins;
    for (const auto& n : names) plugins += (plugins.empty() ? "" : ", ") + n;
    errors->push_back("the code asks for '" + key.key + "', which no plugin made from [" + table + "] (" + plugins +
                      ") declares: add it to its describe()");
    return true;
  }
  return false;
}

TEST(ConfigReference, ListsEveryKeyTheCodeAsksForAndNoOther) {
  const fs::path tmp = fs::path(::testing::TempDir()) / ("cgda_docs_config_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  fs::copy(kRepo / "configs", tmp / "configs", fs::copy_options::recursive);
  const auto checks = write_configs(tmp / "configs");
  ASSERT_FALSE(::testing::Test::HasFatalFailure());

  // What the code asks for, over every check, and which plugins were loaded.
  std::set<Key> asked;
  std::set<std::string> loaded;
  std::vector<std::string> errors;
  std::map<std::string, cgda::PluginDescription> declared;
  for (const auto& p : cgda::PluginLoader({fs::path(CGDA_PLUGIN_DIR)}).list()) declared[p.name] = p.description;
  for (const auto& c : checks) {
    std::vector<std::string> args = {(kBin / "cgda-host").string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    args.push_back("--check");
    args.push_back("--list-keys");
    args.push_back("--quiet");
    const Result r = run(args, tmp);
    ASSERT_EQ(r.status, 0) << c.args[1] << ":\n" << r.err;
    const std::set<std::string> kinds = {"feature", "simulator", "robot", "optimizer", "strategy"};
    // The plugins of this check by the table they were made from
    // ("strategy" -> oet; "features[]" -> each feature plugin).
    std::map<std::string, std::set<std::string>> at_table;
    for (const auto& line : split(r.out, '\n')) {
      std::istringstream words(line);
      std::string kind, name;
      if (line.rfind("  ", 0) == 0 && words >> kind >> name && kinds.count(kind)) {
        loaded.insert(name);
        const auto open = line.rfind("  [");
        if (open != std::string::npos && line.back() == ']')
          at_table[fold(line.substr(open + 3, line.size() - open - 4))].insert(name);
      }
    }
    int rows = 0;
    for (const auto& line : split(r.out, '\n')) {
      const auto cells = split(line, '\t');
      if (cells.size() != 4) continue;
      ++rows;
      if (cells[2] == "table") continue;  // tables are headings in the doc
      const fs::path source(cells[0]);
      const std::string space = source.parent_path().filename() == "worlds" ? "world" : "run";
      const Key key{space, cells[1], cells[2],
                    cells[3] == "(required)" ? std::nullopt : std::optional<std::string>(cells[3])};
      // A key of a plugin's table is the plugin's declaration's business.
      if (space == "run" && declared_by_plugin(key, at_table, declared, &errors)) continue;
      asked.insert(key);
    }
    EXPECT_GT(rows, 10) << c.args[1] << ": --list-keys printed almost nothing:\n" << r.out;
  }
  // Every reference plugin must be loaded by some check, or its keys would
  // escape this test.
  const Result list = run({(kBin / "cgda-host").string(), "--list-plugins"}, tmp);
  ASSERT_EQ(list.status, 0) << list.err;
  // Object plugins are loaded by the simulator, from the world files: one
  // is reached when a world of the checks names it as an object's type.
  std::string worlds;
  for (const auto& e : fs::directory_iterator(tmp / "configs" / "worlds"))
    if (e.path().extension() == ".toml") worlds += cgda::test::read_file(e.path());
  const std::regex type_line("type = \"([a-z_0-9]+)\"");
  for (std::sregex_iterator it(worlds.begin(), worlds.end(), type_line), stop; it != stop; ++it)
    loaded.insert((*it)[1].str());
  fs::remove_all(tmp);
  int plugins = 0;
  for (const auto& line : split(list.out, '\n')) {
    std::istringstream words(line);
    std::string kind, name;
    if (!(words >> kind >> name)) continue;
    ++plugins;
    if (!loaded.count(name))
      errors.push_back("the reference plugin '" + name + "' (" + kind +
                       ") is loaded by none of the checks in tests/docs/docs_test.cc: add one, and its keys to "
                       "docs/config.md");
  }
  EXPECT_GE(plugins, 12) << list.out;
  const auto documented = documented_keys(cgda::test::read_file(kRepo / "docs" / "config.md"), &errors);
  // A documented default is compared with the code's; free text (no code
  // span: "required", "the config's folder") stands for a computed one.
  auto same = [](const Key& code, const Key& doc) {
    return code.space == doc.space && code.key == doc.key && code.type == doc.type &&
           (!doc.default_value || doc.default_value == code.default_value) &&
           (code.default_value || !doc.default_value);
  };
  for (const auto& code : asked) {
    bool found = false;
    for (const auto& doc : documented) found = found || same(code, doc);
    if (!found) {
      std::string hint;
      for (const auto& doc : documented)
        if (doc.space == code.space && doc.key == code.key) hint += "\n    the doc has: " + show(doc);
      errors.push_back("asked by the code, missing from docs/config.md: " + show(code) + hint);
    }
  }
  for (const auto& doc : documented) {
    if (doc.space == "cgda-world") continue;  // the next test's
    bool found = false;
    for (const auto& code : asked) found = found || same(code, doc);
    if (!found) errors.push_back("in docs/config.md, never asked by the code: " + show(doc));
  }
  std::string all;
  for (const auto& e : errors) all += e + "\n";
  EXPECT_TRUE(errors.empty()) << errors.size() << " differences between docs/config.md and the code:\n" << all;
}

TEST(ConfigReference, HoldsEveryReferencePluginsDeclaredKeys) {
  const std::string doc = cgda::test::read_file(kRepo / "docs" / "config.md");
  const fs::path tmp = fs::path(::testing::TempDir()) / ("cgda_docs_plugins_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const auto found = cgda::PluginLoader({fs::path(CGDA_PLUGIN_DIR)}).list();
  EXPECT_GE(found.size(), 12u);
  std::set<std::string> names;
  for (const auto& p : found) {
    names.insert(p.name);
    const std::string start = kBlockStart + p.name + " --markdown -->\n";
    const auto begin = doc.find(start);
    const Result r = run({(kBin / "cgda-host").string(), "--describe", p.name, "--markdown"}, tmp);
    ASSERT_EQ(r.status, 0) << r.err;
    if (begin == std::string::npos) {
      ADD_FAILURE() << "docs/config.md has no table of plugin '" << p.name << "''s keys: add\n" << start << r.out
                    << kBlockEnd;
      continue;
    }
    const auto end = doc.find(kBlockEnd, begin);
    ASSERT_NE(end, std::string::npos) << start << "has no " << kBlockEnd;
    const std::string block = doc.substr(begin + start.size(), end - begin - start.size());
    EXPECT_EQ(block, r.out) << "docs/config.md's table of plugin '" << p.name
                            << "' differs from its declarations; replace it with the output of `cgda-host --describe "
                            << p.name << " --markdown`";
  }
  // No block for a plugin that does not exist (or no longer does).
  for (std::size_t at = doc.find(kBlockStart); at != std::string::npos; at = doc.find(kBlockStart, at + 1)) {
    std::istringstream words(doc.substr(at + kBlockStart.size()));
    std::string name;
    words >> name;
    EXPECT_TRUE(names.count(name)) << "docs/config.md has a table of keys of '" << name << "', no reference plugin";
  }
  fs::remove_all(tmp);
}

// Every tool: framework/apps/*.cc, framework/dds/apps/*.cc, framework/dds/bench/*.cc,
// framework/view/*.cc, and the tools a plugin ships (plugins/simbody/probe/*.cc).
std::vector<std::string> tools() {
  std::vector<std::string> out;
  for (const char* dir : {"framework/apps", "framework/dds/apps", "framework/dds/bench", "framework/view", "plugins/simbody/probe"}) {
    if (!fs::is_directory(kRepo / dir)) continue;
    for (const auto& e : fs::directory_iterator(kRepo / dir))
      if (e.path().extension() == ".cc") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CliReference, NamesEveryOptionOfEveryTool) {
  const std::string doc = cgda::test::read_file(kRepo / "docs" / "cli.md");
  const fs::path tmp = fs::path(::testing::TempDir()) / ("cgda_docs_cli_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const auto all = tools();
  ASSERT_GE(all.size(), 5u);
  for (const auto& tool : all) {
    SCOPED_TRACE(tool);
    // The tool's section: from "## `tool`" to the next "## ".
    const std::string heading = "## `" + tool + "`";
    const auto begin = doc.find(heading + "\n");
    if (begin == std::string::npos) {
      ADD_FAILURE() << "docs/cli.md has no section '" << heading << "'";
      continue;
    }
    const auto end = doc.find("\n## ", begin + heading.size());
    const std::string section = doc.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const fs::path exe = kBin / tool;
    if (!fs::exists(exe)) {
      if (tool == "cgda-dds-bench" && !CGDA_BENCHMARKS_BUILT) continue;  // built with the benchmarks only
      ADD_FAILURE() << exe << " was not built";
      continue;
    }
    const Result r = run({exe.string(), "--help"}, tmp);
    EXPECT_EQ(r.status, 0) << r.err;
    const std::regex option(R"((^|[\s,\[])(--[a-z][a-z0-9-]*))");
    std::set<std::string> options;
    for (std::sregex_iterator it(r.out.begin(), r.out.end(), option), stop; it != stop; ++it)
      options.insert((*it)[2].str());
    EXPECT_GE(options.size(), 1u) << r.out;
    for (const auto& o : options)
      EXPECT_NE(section.find(o), std::string::npos) << "docs/cli.md's section on " << tool << " lacks " << o;
  }
  fs::remove_all(tmp);
}

}  // namespace

namespace {

// The algorithms the code, configs and docs cite are in docs/algorithms.md:
// every "algorithms.md §N" names one of its sections, every link to it one
// of its headings, and nothing cites a document outside the repository.
TEST(Algorithms, EveryCitationNamesASectionOfDocsAlgorithms) {
  const std::string page = cgda::test::read_file(kRepo / "docs" / "algorithms.md");
  std::set<std::string> sections, anchors;
  const std::regex heading(R"(^## (([0-9]+)\. .*)$)");
  std::istringstream lines(page);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, heading)) continue;
    sections.insert(m[2].str());
    std::string slug;  // GitHub's: lower case, punctuation dropped, spaces to '-'
    for (char c : m[1].str()) {
      if (std::isalnum(static_cast<unsigned char>(c))) slug += static_cast<char>(std::tolower(c));
      else if (c == ' ' || c == '-') slug += '-';
    }
    anchors.insert(slug);
  }
  ASSERT_GE(sections.size(), 7u) << page;
  const std::regex cite(R"(algorithms\.md §([0-9]+))"), link(R"(algorithms\.md#([a-z0-9-]+))");
  int citations = 0;
  for (const char* dir : {"framework", "plugins", "configs", "docs", "tests", "idl", "scripts"}) {
    for (const auto& e : fs::recursive_directory_iterator(kRepo / dir)) {
      if (!e.is_regular_file()) continue;
      const std::string ext = e.path().extension().string();
      if (ext != ".cc" && ext != ".h" && ext != ".md" && ext != ".toml" && ext != ".txt" && ext != ".sh") continue;
      const std::string text = cgda::test::read_file(e.path());
      const std::string spec = std::string("SPEC") + " §";  // not itself a citation
      EXPECT_EQ(text.find(spec), std::string::npos) << e.path() << " cites a document outside the repository";
      for (std::sregex_iterator it(text.begin(), text.end(), cite), stop; it != stop; ++it, ++citations)
        EXPECT_TRUE(sections.count((*it)[1].str())) << e.path() << ": no section " << (*it)[1] << " in docs/algorithms.md";
      for (std::sregex_iterator it(text.begin(), text.end(), link), stop; it != stop; ++it)
        EXPECT_TRUE(anchors.count((*it)[1].str())) << e.path() << ": no heading #" << (*it)[1] << " in docs/algorithms.md";
    }
  }
  EXPECT_GT(citations, 50);
}

}  // namespace

// cgda-world's own keys ([robot], [[robot.parts]], [[interventions]], [dds],
// [plugins]) against the "## cgda-world" section. The [simulator] table is
// the simulator plugin's (its block above, tested by the test before) and
// the world files' keys are the "## World files" section's.
TEST(ConfigReference, ListsEveryKeyCgdaWorldAsksForAndNoOther) {
  const fs::path tmp = fs::path(::testing::TempDir()) / ("cgda_docs_world_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  fs::copy(kRepo / "configs", tmp / "configs", fs::copy_options::recursive);
  // The shipped worlds, and variants with an intervention of every kind
  // (their keys are asked only when present).
  {
    std::ofstream(tmp / "configs" / "paint-world-interventions.toml")
        << "extends = \"paint-world.toml\"\n"
           "[[interventions]]\nafter_step = 3\nwhat = \"paint_cells\"\ncells = [0, 1]\n"
           "[[interventions]]\nat_time_s = 2\nwhat = \"clean_cells\"\nobject = \"wall\"\ncells = [0]\n"
           "[[interventions]]\nafter_step = 1\nwhat = \"push_joint\"\njoint = \"r_elbow_pitch\"\ndelta_deg = 5\n";
    std::ofstream(tmp / "configs" / "iron-world-interventions.toml")
        << "extends = \"iron-world.toml\"\n"
           "[[interventions]]\nafter_step = 2\nwhat = \"move_board\"\ndz = 0.01\n";
  }
  std::set<Key> asked;
  for (const char* config :
       {"paint-world.toml", "iron-world.toml", "paint-world-interventions.toml", "iron-world-interventions.toml",
        "paint-world-ros2.toml"}) {
    const Result r = run({(kBin / "cgda-world").string(), "--config", (tmp / "configs" / config).string(),
                          "--domain", "162", "--check", "--list-keys"},
                         tmp);
    ASSERT_EQ(r.status, 0) << config << ":\n" << r.err;
    int rows = 0;
    for (const auto& line : split(r.out, '\n')) {
      const auto cells = split(line, '\t');
      if (cells.size() != 4) continue;
      ++rows;
      if (cells[2] == "table") continue;
      if (fs::path(cells[0]).parent_path().filename() == "worlds") continue;
      if (cells[1].rfind("simulator.", 0) == 0) continue;
      asked.insert({"cgda-world", fold(cells[1]), cells[2],
                    cells[3] == "(required)" ? std::nullopt : std::optional<std::string>(cells[3])});
    }
    EXPECT_GT(rows, 10) << config << ": --list-keys printed almost nothing:\n" << r.out;
  }
  fs::remove_all(tmp);
  std::vector<std::string> errors;
  std::vector<Key> documented;
  for (const auto& k : documented_keys(cgda::test::read_file(kRepo / "docs" / "config.md"), &errors))
    if (k.space == "cgda-world") documented.push_back(k);
  EXPECT_GT(documented.size(), 5u) << "docs/config.md has no \"## cgda-world\" section with its keys";
  auto same = [](const Key& code, const Key& doc) {
    return code.key == doc.key && code.type == doc.type &&
           (!doc.default_value || doc.default_value == code.default_value) &&
           (code.default_value || !doc.default_value);
  };
  for (const auto& code : asked) {
    bool found = false;
    for (const auto& doc : documented) found = found || same(code, doc);
    if (!found) errors.push_back("asked by cgda-world, missing from docs/config.md: " + show(code));
  }
  for (const auto& doc : documented) {
    bool found = false;
    for (const auto& code : asked) found = found || same(code, doc);
    if (!found) errors.push_back("in docs/config.md's cgda-world section, never asked by cgda-world: " + show(doc));
  }
  std::string all;
  for (const auto& e : errors) all += e + "\n";
  EXPECT_TRUE(errors.empty()) << errors.size() << " differences between docs/config.md and cgda-world:\n" << all;
}
