// Files read by the tools: action models, demonstrations, worlds, URDFs,
// and 50 MiB tokens, which no message may echo whole.
#include <gtest/gtest.h>

#include "catalogue.h"
#include "test_files.h"

namespace cgda::robustness {
namespace {

// cgda-host --check on the copied configs/paint.toml with `file` (relative
// to configs/) written with `text` first.
Case check_with(std::string name, std::string file, std::string text, std::vector<std::string> extra,
                std::string error, std::string config = "configs/paint.toml") {
  std::vector<std::string> args = {"--check", "--config", config};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), "cgda-host", std::move(args), 2, std::move(error),
          [file, text](const fs::path& dir) {
            with_configs(dir);
            write(dir, "configs/" + file, text);
          }};
}

// cgda-host --check on the copied configs/paint.toml with `extra`.
Case check(std::string name, std::vector<std::string> extra, std::string error) {
  std::vector<std::string> args = {"--check", "--config", "configs/paint.toml"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), "cgda-host", std::move(args), 2, std::move(error), with_configs};
}

// cgda-generalize over demonstrations d/1.txt (good) and d/2.txt (`bad`).
Case generalize(std::string name, std::string bad, std::string error, std::string fields = "2") {
  return {std::move(name), "cgda-generalize", {"--tmin", "1", "d/*.txt:" + fields}, 1, std::move(error),
          [bad](const fs::path& dir) {
            write(dir, "d/1.txt", "0 0 1\n0 1 2\n0 2 3\n0 3 4\n");
            write(dir, "d/2.txt", bad);
          }};
}

// cgda-recognize of `observed` against a good model.
Case recognize(std::string name, std::string model, std::string observed, std::vector<std::string> extra,
               std::string error) {
  std::vector<std::string> args = {"--model", "m.txt", "--observed", "o.txt"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), "cgda-recognize", std::move(args), 1, std::move(error),
          [model, observed](const fs::path& dir) {
            write(dir, "m.txt", model);
            write(dir, "o.txt", observed);
          }};
}

// cgda-host --check on the copied configs/paint.toml, its world
// worlds/paint.toml with `from` replaced by `to`.
Case edit_world(std::string name, std::string from, std::string to, std::string error) {
  return {std::move(name), "cgda-host", {"--check", "--config", "configs/paint.toml"}, 2, std::move(error),
          [from, to](const fs::path& dir) {
            with_configs(dir);
            const fs::path world = dir / "configs/worlds/paint.toml";
            std::string text = test::read_file(world);
            const std::size_t at = text.find(from);
            ASSERT_NE(at, std::string::npos) << from;
            write(dir, "configs/worlds/paint.toml", text.replace(at, from.size(), to));
          }};
}

const std::string kModel = "# features: a b\n1 2\n3 4\n5 6\n";

// A URDF of one revolute joint with `limit` as its <limit> element.
std::string urdf(const std::string& joint_type, const std::string& limit) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n  <link name=\"arm\"/>\n"
         "  <joint name=\"j\" type=\"" + joint_type + "\">\n    <parent link=\"base\"/>\n    <child link=\"arm\"/>\n"
         "    <axis xyz=\"0 0 1\"/>\n    " + limit + "\n  </joint>\n</robot>\n";
}

}  // namespace

std::vector<Case> file_cases() {
  std::vector<Case> c;
  // ---- action models (action.model = models/paint.txt)
  c.push_back(check_with("model_nan", "models/paint.txt", "# features: painted_percent\n10\nnan\n30\n", {},
                         R"(models/paint.txt:3: column 1: expected a finite number, found 'nan')"));
  c.push_back(check_with("model_inf", "models/paint.txt", "# features: painted_percent\n10\n1e999\n", {},
                         R"(models/paint.txt:3: column 1: expected a finite number, found '1e999')"));
  c.push_back(check_with("model_word", "models/paint.txt", "# features: painted_percent\n10\nten\n", {},
                         R"(models/paint.txt:3: column 1: expected a number, found 'ten')"));
  c.push_back(check_with("model_ragged", "models/paint.txt", "10 1\n20\n", {},
                         R"(models/paint.txt:2: expected 2 columns \(as on line 1\), found 1)"));
  c.push_back(check_with("model_empty", "models/paint.txt", "", {}, R"(models/paint.txt: no goal rows)"));
  c.push_back(check_with("model_huge_token", "models/paint.txt", "# features: painted_percent\n10\n" + kHuge + "\n",
                         {}, "models/paint.txt:3: column 1: expected a number, found 'x{80}\u2026\\(52428800 bytes\\)'"));
  c.push_back(check_with("model_two_features_lines", "models/paint.txt", "# features: a\n# features: b\n1\n", {},
                         R"(models/paint.txt:2: a second '# features:' line)"));
  c.push_back(check("model_is_a_folder", {"--set", "action.model=\"teo\""}, R"(--set action.model: .*configs/teo)"));
  // ---- demonstrations (cgda-generalize)
  c.push_back(generalize("demo_nan", "0 0 1\n0 1 nan\n", R"(d/2.txt:2: field 2: expected a finite number, found 'nan')"));
  c.push_back(generalize("demo_inf_time", "0 0 1\n0 inf 2\n", R"(d/2.txt:2: field 1: expected a finite number, found 'inf')"));
  c.push_back(generalize("demo_time_backwards", "0 0 1\n0 2 2\n0 1 3\n",
                         R"(d/2.txt:3: timestamp 1 is earlier than 2 on line 2)"));
  c.push_back(generalize("demo_too_few_fields", "0 0 1\n0 1\n", R"(d/2.txt:2: expected at least 3 fields, found 2)"));
  c.push_back(generalize("demo_huge_token", "0 0 1\n0 1 " + kHuge + "\n",
                         "d/2.txt:2: field 2: expected a number, found 'x{80}\u2026\\(52428800 bytes\\)'"));
  c.push_back(generalize("demo_field_number_huge", "0 0 1\n", R"(expected a field number \(0-based\), found '99999999999')",
                         "99999999999"));
  // ---- observed trajectories (cgda-recognize)
  c.push_back(recognize("observed_nan", kModel, "1 2\nnan 4\n", {}, R"(o.txt:2: column 1: expected a finite number, found 'nan')"));
  c.push_back(recognize("observed_too_few_columns", kModel, "1 2\n3\n", {}, R"(o.txt:2: expected 2 columns)"));
  c.push_back(recognize("recognize_scales_nan", kModel, "1 2\n3 4\n", {"--scales", "1,nan"},
                        R"(discrepancy: scale 1 is nan; expected a positive finite number)"));
  c.push_back(recognize("recognize_scales_inf", kModel, "1 2\n3 4\n", {"--scales", "inf,1"}, R"(discrepancy: scale 0 is inf; expected a positive finite number)"));
  Case mode = recognize("recognize_bad_mode", kModel, "1 2\n3 4\n", {"--mode", "independant"},
                        R"(--mode: independant not in \{independent,multivariate\})");
  mode.status = 2;  // a usage error
  c.push_back(std::move(mode));
  // ---- worlds (simulator.world = worlds/paint.toml)
  c.push_back(check_with("world_object_nan", "worlds/bad.toml",
                         "[robot]\nmax_step_deg = 2.0\n[tool]\nlink = \"r_wrist_pitch_link\"\nxyz = [0.0, 0.0, nan]\n",
                         {"--set", "simulator.world=\"worlds/bad.toml\""},
                         R"(worlds/bad.toml:5:[0-9]+: key 'tool.xyz\[2\]': expected a finite number, found float nan)"));
  c.push_back(edit_world("world_unknown_object_type", "type = \"paintable_surface\"", "type = \"paintable_surfac\"",
                         R"(worlds/paint.toml:[0-9]+:[0-9]+: .*'paintable_surfac'.*did you mean 'paintable_surface')"));
  c.push_back(edit_world("world_rows_2pow32", "rows = 8", "rows = 4294967304",
                         R"(worlds/paint.toml:[0-9]+:[0-9]+: key 'objects\[0\].rows': expected an integer in \[1, 256\], found 4294967304)"));
  c.push_back(edit_world("world_camera_noise_inf", "noise_sigma = 12.0", "noise_sigma = inf",
                         R"(worlds/paint.toml:[0-9]+:[0-9]+: key 'camera.noise_sigma': expected a finite number, found float inf)"));
  c.push_back(check_with("world_syntax_error", "worlds/bad.toml", "[robot\n",
                         {"--set", "simulator.world=\"worlds/bad.toml\""}, R"(worlds/bad.toml:1:.*TOML syntax error)"));
  c.push_back(edit_world("world_initial_beyond_limit", "r_wrist_yaw = 45.0 }", "r_wrist_yaw = 200.0 }",
                         R"(worlds/paint.toml: key 'robot.initial_deg.r_wrist_yaw': expected a value within the joint's limits \[-90, 90\] deg, found 200)"));
  c.push_back(check("world_missing", {"--set", "simulator.world=\"worlds/none.toml\""},
                    R"(--set simulator.world: file not found: .*worlds/none.toml)"));
  // ---- URDFs (simulator.model = teo/teo.urdf)
  c.push_back(check_with("urdf_not_xml", "teo/bad.urdf", "this is no URDF\n", {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: not a valid URDF)"));
  c.push_back(check_with("urdf_empty", "teo/bad.urdf", "", {"--set", "simulator.model=\"teo/bad.urdf\""}, R"(teo/bad.urdf: not a valid URDF)"));
  // TinyXML 2.6 (under urdfdom) reads past its buffer on a UTF-8 sequence
  // cut short at the end (found by the urdf fuzzer): refused before it.
  c.push_back(check_with("urdf_utf8_cut_short", "teo/bad.urdf", urdf("revolute", "") + "<!-- \xDF",
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf:12: not a valid URDF: byte [0-9]+ \(0xDF\) is not UTF-8)"));
  c.push_back(check_with("urdf_latin1_comment", "teo/bad.urdf", "<!-- caf\xE9 -->\n" + urdf("revolute", ""),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf:1: not a valid URDF: byte 8 \(0xE9\) is not UTF-8)"));
  c.push_back(check_with("urdf_utf8_surrogate", "teo/bad.urdf", "<!-- \xED\xA0\x80 -->\n" + urdf("revolute", ""),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf:1: not a valid URDF: byte 5 \(0xED\) is not UTF-8)"));
  c.push_back(check_with("urdf_prismatic_joint", "teo/bad.urdf",
                         urdf("prismatic", "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
                         {"--set", "simulator.model=\"teo/bad.urdf\""}, R"(teo/bad.urdf: joint 'j' has a type the simulator does not handle)"));
  c.push_back(check_with("urdf_limit_nan", "teo/bad.urdf",
                         urdf("revolute", "<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: (not a valid URDF|revolute joint 'j' needs <limit lower upper> with finite lower <= upper))"));
  c.push_back(check_with("urdf_limits_reversed", "teo/bad.urdf",
                         urdf("revolute", "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: revolute joint 'j' needs <limit lower upper> with finite lower <= upper)"));
  c.push_back(check("urdf_missing", {"--set", "simulator.model=\"teo/none.urdf\""},
                    R"(--set simulator.model: file not found: .*teo/none.urdf)"));
  // ---- 50 MiB tokens in a config
  c.push_back(check_with("config_huge_string", "bad.toml",
                         "extends = \"paint.toml\"\n[action]\ndtw = \"" + kHuge + "\"\n",
                         {},
                         "key 'action.dtw': expected one of 'independent', 'multivariate', found \"x{80}\u2026\\(52428800 bytes\\)\"",
                         "configs/bad.toml"));
  c.push_back(check_with("config_huge_key", "bad.toml", "extends = \"paint.toml\"\n[run]\n" + kHuge + " = 1\n",
                         {}, "key 'run.x{76}\u2026\\(52428804 bytes\\)': unknown key",
                         "configs/bad.toml"));
  c.push_back(check_with("config_huge_bare_word", "bad.toml", "[run]\nseed = " + kHuge + "\n",
                         {}, R"(bad.toml:2:.*TOML syntax error)",
                         "configs/bad.toml"));
  return c;
}

}  // namespace cgda::robustness
