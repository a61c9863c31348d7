// Files read by the tools: action models, demonstrations, worlds, URDFs,
// and 50 MiB tokens, which no message may echo whole.
#include <sys/stat.h>

#include <fstream>
#include <functional>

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

// cgda-host --check on the copied configs/paint.toml with `extra`, where
// `file` (relative to configs/) is a FIFO.
Case check_with_fifo(std::string name, std::string file, std::vector<std::string> extra, std::string error) {
  std::vector<std::string> args = {"--check", "--config", "configs/paint.toml"};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), "cgda-host", std::move(args), 2, std::move(error), [file](const fs::path& dir) {
            with_configs(dir);
            fifo(dir, "configs/" + file);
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

// cgda-generalize over demonstrations d/1.txt (`first`) and d/2.txt
// (`second`), both given: files with header rows, fields by name.
Case generalize_both(std::string name, std::string first, std::string second, std::string fields,
                     std::string error) {
  return {std::move(name), "cgda-generalize", {"--tmin", "1", "d/*.txt:" + fields}, 1, std::move(error),
          [first, second](const fs::path& dir) {
            write(dir, "d/1.txt", first);
            write(dir, "d/2.txt", second);
          }};
}

const std::string kHeaderDemo = "id,time,x\n0,0,1\n0,1,2\n0,2,3\n";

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

// A URDF whose one link has `inertial` inside <inertial>.
std::string urdf_with_inertial(const std::string& inertial) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n  <link name=\"arm\">\n"
         "    <inertial>" + inertial + "</inertial>\n  </link>\n"
         "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"base\"/>\n    <child link=\"arm\"/>\n"
         "    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"
         "  </joint>\n</robot>\n";
}

// A URDF of one chain of `joints` revolute joints.
std::string urdf_chain(int joints) {
  std::string out = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"l0\"/>\n";
  for (int k = 1; k <= joints; ++k)
    out += "  <link name=\"l" + std::to_string(k) + "\"/>\n  <joint name=\"j" + std::to_string(k) +
           "\" type=\"revolute\"><parent link=\"l" + std::to_string(k - 1) + "\"/><child link=\"l" +
           std::to_string(k) + "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
           "velocity=\"1\"/></joint>\n";
  return out + "</robot>\n";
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
  // ---- demonstrations with a header row or commas (docs/algorithms.md §1)
  c.push_back(generalize("demo_empty_field", "0,0,1\n0,,2\n",
                         R"(d/2.txt:2: field 1 is empty; expected a value between the commas)"));
  c.push_back(generalize("demo_header_without_time", "id,stamp,x\n0,0,1\n0,1,2\n",
                         R"(d/2.txt:1: the header names no time column \(expected one named 'time', 't' or 'time_s'\); its columns: id, stamp, x)"));
  c.push_back(generalize("demo_header_ragged", "id,time,x\n0,0,1\n0,1\n",
                         R"(d/2.txt:3: expected 3 fields, as the header on line 1 names, found 2)"));
  c.push_back(generalize("demo_fields_numbers_and_names", "0 0 1\n",
                         R"(expected a column name, found '3'; FIELDS are all numbers or all column names)", "x,3"));
  c.push_back(generalize_both("demo_name_without_header", kHeaderDemo, "0 0 1\n0 1 2\n", "x",
                              R"(d/2.txt:1: no header row, so column 'x' cannot be found by name)"));
  c.push_back(generalize_both("demo_name_missing", kHeaderDemo, "id,time,ex\n0,0,1\n0,1,2\n", "x",
                              R"(d/2.txt:1: no column named 'x'; the header's columns: id, time, ex \(did you mean 'ex'\?\))"));
  c.push_back(generalize_both("demo_header_huge_name", kHeaderDemo, "id,time," + kHuge + "\n0,0,1\n", "x",
                              "d/2.txt:1: no column named 'x'; the header's columns: id, time, x{310}\u2026\\(52428810 bytes\\)"));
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
  // ---- a camera that does not see the wall (no silent wrong perception)
  c.push_back(edit_world("world_box_before_the_wall", "seed = 1",
                         "seed = 1\n[[objects]]\ntype = \"rigid_box\"\nname = \"crate\"\n"
                         "xyz = [0.32, -0.175, 0.45]\nsize_m = [0.08, 0.08, 0.08]\n",
                         R"(worlds/paint.toml:[0-9]+:[0-9]+: table 'objects\[0\]': the camera cannot see all of object 'wall', whose features it reads: it is behind object 'crate' \([0-9]+ of its [0-9]+ pixels\))"));
  // ---- the arm inside the world at its start (every move would be refused)
  c.push_back(edit_world("world_box_in_the_arm", "seed = 1",
                         "seed = 1\n[[objects]]\ntype = \"rigid_box\"\nname = \"crate\"\n"
                         "xyz = [0.0, -0.347, 0.35]\nsize_m = [0.1, 0.1, 0.1]\n",
                         R"(worlds/paint.toml: at the start, link 'r_elbow_pitch_link' of the robot is inside object 'crate' \(rigid_box\) by [0-9.]+ mm, so every move would be infeasible: move the object \(.*worlds/paint.toml:[0-9]+:[0-9]+: table 'objects\[1\]'\) or the arm \(key 'robot.initial_deg'\))"));
  c.push_back(edit_world("world_tool_contact_not_bool", "type = \"paintable_surface\"\ntool_contact = true",
                         "type = \"paintable_surface\"\ntool_contact = \"yes\"",
                         R"(worlds/paint.toml:[0-9]+:[0-9]+: key 'objects\[0\].tool_contact': expected true or false, found string .yes.)"));
  c.push_back(edit_world("world_camera_looks_away", "look_at_xyz = [0.59, -0.35, 0.27]",
                         "look_at_xyz = [0.59, 1.5, 0.27]", R"(object 'wall', whose features it reads: it is out of view)"));
  c.push_back(edit_world("world_camera_sees_part_of_the_wall", "fov_deg = 75.0", "fov_deg = 40.0",
                         R"(object 'wall', whose features it reads: it is partly out of view \([0-9]+ of its [0-9]+ pixels on the edge)"));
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
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: joint 'j' is prismatic, which cgda does not take \(it takes revolute, continuous and fixed joints; docs/urdf.md\))"));
  c.push_back(check_with("urdf_floating_joint", "teo/bad.urdf", urdf("floating", ""),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: joint 'j' is floating, which cgda does not take)"));
  // urdfdom refuses a revolute joint without <limit> with a line of its own
  // on stderr: the error now says what it said, and what to write.
  c.push_back(check_with("urdf_revolute_without_limit", "teo/bad.urdf", urdf("revolute", ""),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: not a valid URDF: urdfdom says: Joint \[j\] is of type REVOLUTE but it does not specify limits.*; a revolute or prismatic joint needs <limit lower="..." upper="..." effort="..." velocity="..."/>)"));
  c.push_back(check_with("urdf_mimic_joint", "teo/bad.urdf",
                         urdf("revolute", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
                                          "<mimic joint=\"j\" multiplier=\"1\"/>"),
                         {"--set", "simulator.model=\"teo/bad.urdf\""},
                         R"(teo/bad.urdf: joint 'j' has a <mimic>, which cgda does not take)"));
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
  // ---- 8 MiB tokens in a config (a 50 MiB file is past the config cap)
  c.push_back(check_with("config_huge_string", "bad.toml",
                         "extends = \"paint.toml\"\n[action]\ndtw = \"" + kLarge + "\"\n",
                         {},
                         "key 'action.dtw': expected one of 'independent', 'multivariate', found \"x{80}\u2026\\(8388608 bytes\\)\"",
                         "configs/bad.toml"));
  c.push_back(check_with("config_huge_key", "bad.toml", "extends = \"paint.toml\"\n[run]\n" + kLarge + " = 1\n",
                         {}, "key 'run.x{76}\u2026\\(8388612 bytes\\)': unknown key",
                         "configs/bad.toml"));
  c.push_back(check_with("config_huge_bare_word", "bad.toml", "[run]\nseed = " + kLarge + "\n",
                         {}, R"(bad.toml:2:.*TOML syntax error)",
                         "configs/bad.toml"));
  // Outputs onto what the run read (every file the host loaded, not only
  // the config): refused before anything is written, --check included.
  c.push_back(check("report_onto_the_action_model", {"--report", "configs/models/paint.txt"},
                    R"(configs/models/paint.txt: cannot write the run report: it is the input)"));
  c.push_back(check("report_onto_the_world", {"--report", "configs/worlds/paint.toml"},
                    R"(configs/worlds/paint.toml: cannot write the run report: it is the input)"));
  c.push_back(check("log_onto_the_urdf", {"--log", "configs/teo/teo.urdf"},
                    R"(configs/teo/teo.urdf: cannot write the step log: it is the input)"));
  c.push_back(Case{"report_onto_the_extended_config",
                   "cgda-host",
                   {"--check", "--config", "configs/paint-misplaced.toml", "--report", "configs/paint.toml"},
                   2,
                   R"(configs/paint.toml: cannot write the run report: it is the input)",
                   with_configs});
  // Inputs that are not regular files: refused by kind, never read (a FIFO
  // would wait for a writer, /dev/zero fill memory).
  c.push_back(Case{"config_is_a_fifo",
                   "cgda-host",
                   {"--check", "--config", "pipe.toml"},
                   2,
                   R"(pipe.toml: cannot read config file: it is a FIFO)",
                   [](const fs::path& dir) { fifo(dir, "pipe.toml"); }});
  c.push_back(Case{"config_is_dev_zero",
                   "cgda-host",
                   {"--check", "--config", "/dev/zero"},
                   2,
                   R"(/dev/zero: cannot read config file: it is a character device)"});
  c.push_back(Case{"extends_a_fifo",
                   "cgda-host",
                   {"--check", "--config", "configs/bad.toml"},
                   2,
                   R"(pipe.toml: cannot read config file: it is a FIFO)",
                   [](const fs::path& dir) {
                     with_configs(dir);
                     write(dir, "configs/bad.toml", "extends = \"pipe.toml\"\n");
                     fifo(dir, "configs/pipe.toml");
                   }});
  c.push_back(check_with_fifo("world_is_a_fifo", "worlds/pipe.toml",
                              {"--set", "simulator.world=\"worlds/pipe.toml\"", "--set",
                               "robot.simulator.world=\"worlds/pipe.toml\""},
                              R"(pipe.toml: cannot read config file: it is a FIFO)"));
  c.push_back(check("urdf_is_dev_zero", {"--set", "simulator.model=\"/dev/zero\""},
                    R"(/dev/zero: cannot read the robot model \(URDF\): it is a character device)"));
  c.push_back(check_with_fifo("action_model_is_a_fifo", "models/pipe.txt", {"--set", "action.model=\"models/pipe.txt\""},
                              R"(pipe.txt: cannot read action model file: it is a FIFO)"));
  c.push_back(Case{"demonstration_is_a_fifo",
                   "cgda-generalize",
                   {"--tmin", "1", "d/*.txt:2"},
                   1,
                   R"(2.txt: cannot read demonstration file: it is a FIFO)",
                   [](const fs::path& dir) {
                     write(dir, "d/1.txt", "0 0 1\n0 1 2\n0 2 3\n0 3 4\n");
                     fifo(dir, "d/2.txt");
                   }});
  c.push_back(Case{"config_larger_than_its_cap",
                   "cgda-host",
                   {"--check", "--config", "big.toml"},
                   2,
                   R"(big.toml: cannot read config file: larger than the 16 MiB a config file may have)",
                   [](const fs::path& dir) { write(dir, "big.toml", "# " + std::string(17u << 20, 'x') + "\n"); }});
  // ---- Depth and range limits (docs/robustness.md): each refused in
  // cgda's words before a recursive parser or the simulator sees it.
  const std::string inertia = "<inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/>";
  const std::vector<std::string> bad_urdf = {"--set", "simulator.model=\"teo/bad.urdf\""};
  c.push_back(check_with("urdf_mass_nan", "teo/bad.urdf", urdf_with_inertial("<mass value=\"nan\"/>" + inertia),
                         bad_urdf, R"(teo/bad.urdf: link 'arm': <mass value> must be a finite number of kg > 0, found (nan|0))"));
  c.push_back(check_with("urdf_mass_inf", "teo/bad.urdf", urdf_with_inertial("<mass value=\"inf\"/>" + inertia),
                         bad_urdf, R"(teo/bad.urdf: link 'arm': <mass value> must be a finite number of kg > 0, found (inf|0))"));
  c.push_back(check_with("urdf_mass_negative", "teo/bad.urdf", urdf_with_inertial("<mass value=\"-2\"/>" + inertia),
                         bad_urdf, R"(teo/bad.urdf: link 'arm': <mass value> must be a finite number of kg > 0, found -2)"));
  c.push_back(check_with("urdf_mass_with_a_unit", "teo/bad.urdf",
                         urdf_with_inertial("<mass value=\"0.8kg\"/>" + inertia), bad_urdf,
                         R"(teo/bad.urdf: (not a valid URDF|link 'arm': <mass value> must be a finite number of kg > 0))"));
  c.push_back(check_with("urdf_inertia_zero", "teo/bad.urdf",
                         urdf_with_inertial("<mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
                                            "iyz=\"0\" izz=\"0.1\"/>"),
                         bad_urdf, R"(teo/bad.urdf: link 'arm': <inertia> must be finite, with ixx, iyy, izz > 0)"));
  c.push_back(check_with("urdf_chain_of_5000_joints", "teo/bad.urdf", urdf_chain(5000), bad_urdf,
                         R"(teo/bad.urdf: not a robot model cgda takes: more than 4096 joints)"));
  c.push_back(check_with("urdf_50000_nested_elements", "teo/bad.urdf",
                         "<?xml version=\"1.0\"?>\n<robot name=\"r\">" + [] {
                           std::string open, close;
                           for (int k = 0; k < 50000; ++k) {
                             open += "<a>";
                             close += "</a>";
                           }
                           return open + close;
                         }() + "</robot>\n",
                         bad_urdf, R"(teo/bad.urdf:2: not a valid URDF: elements nested more than 64 deep)"));
  c.push_back(check_with("config_key_of_50000_parts", "bad.toml",
                         "extends = \"paint.toml\"\n[run]\n" + [] {
                           std::string key = "a";
                           for (int k = 0; k < 50000; ++k) key += ".a";
                           return key;
                         }() + " = 1\n",
                         {}, R"(bad.toml:3: TOML nested more than 64 deep \(a key of more than 64 dotted parts)",
                         "configs/bad.toml"));
  c.push_back(check_with("config_arrays_nested_10000_deep", "bad.toml",
                         "[run]\nx = " + std::string(10000, '[') + std::string(10000, ']') + "\n", {},
                         R"(bad.toml:2: TOML nested more than 64 deep)", "configs/bad.toml"));
  c.push_back(check("set_value_nested_10000_deep", {"--set", "run.x=" + std::string(10000, '[') + std::string(10000, ']')},
                    R"(--set run.x: the value is nested more than 64 deep)"));
  c.push_back(check_with("model_of_one_goal", "models/paint.txt", "# features: painted_percent\n10\n", {},
                         R"(key 'action.model': expected an action model of at least 2 goals .*found 1 goal x 1 feature)"));
  c.push_back(check("scale_that_makes_every_distance_vanish", {"--set", "action.scales=[1e308]"},
                    R"(key 'action.scales\[0\]': a scale of 1e\+308 makes 'painted_percent' .* vanish in every distance)"));
  c.push_back(check("scale_that_makes_a_feature_dominate", {"--set", "action.scales=[1e-300]"},
                    R"(key 'action.scales\[0\]': a scale of 1e-300 makes 'painted_percent' .* dominate in every distance)"));
  // ---- Plugin libraries: checked before they are mapped, and the first
  // of a name on the path is the one meant (never replaced by the build
  // tree's of the same name).
  const auto plugin_case = [](std::string name, std::string error, std::function<void(const fs::path&)> make) {
    return Case{std::move(name), "cgda-host",
                {"--check", "--config", "configs/paint.toml", "--set", "plugins.paths=[\"p\"]"}, 2,
                std::move(error), [make](const fs::path& dir) {
                  with_configs(dir);
                  fs::create_directories(dir / "configs/p");
                  make(dir / "configs/p/libcgda_plugin_sst.so");
                }};
  };
  c.push_back(plugin_case("plugin_truncated_first_on_the_path",
                          R"(optimizer plugin 'sst': library .*p/libcgda_plugin_sst.so rejected: truncated: 4096 bytes, its headers need [0-9]+ \(it comes first on the plugin path\))",
                          [](const fs::path& file) {
                            const std::string lib =
                                test::read_file(fs::path(CGDA_BINARY_DIR) / "lib/cgda/plugins/libcgda_plugin_sst.so");
                            std::ofstream(file, std::ios::binary) << lib.substr(0, 4096);
                          }));
  c.push_back(plugin_case("plugin_fifo_first_on_the_path",
                          R"(optimizer plugin 'sst': library .*p/libcgda_plugin_sst.so rejected: it is a FIFO, not a library)",
                          [](const fs::path& file) { fifo(file.parent_path(), file.filename().string()); }));
  c.push_back(plugin_case("plugin_not_elf_first_on_the_path",
                          R"(optimizer plugin 'sst': library .*p/libcgda_plugin_sst.so rejected: not an ELF shared library)",
                          [](const fs::path& file) { std::ofstream(file) << "not a library\n"; }));
  return c;
}

}  // namespace cgda::robustness
