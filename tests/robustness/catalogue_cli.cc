// Command lines: durations that are no finite number, integers beyond an
// option's type, long arguments; and outputs that must never destroy what
// is there (--report onto a folder, a FIFO or a symlink; --out equal to an
// input), a run's output left untouched when the run is refused.
#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "catalogue.h"
#include "test_files.h"

namespace cgda::robustness {
namespace {

// The atomic writer that refuses what is not a regular file, and the check
// that an output is not an input: issue 11 item 5, on another branch.

Case usage(std::string name, std::string tool, std::vector<std::string> args, std::string error) {
  return {std::move(name), std::move(tool), std::move(args), 2, std::move(error)};
}

// The toy run (fast, no DDS) with `args` after it.
std::vector<std::string> toy_run(std::vector<std::string> args) {
  std::vector<std::string> out = {"--config", "toy.toml", "--no-dds", "--quiet"};
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

}  // namespace

std::vector<Case> cli_cases() {
  std::vector<Case> c;
  const std::string world = "configs/paint-world.toml";
  // ---- durations: finite, >= 0, at most 1e9 s
  for (const auto& [tag, value] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "nan"}, {"inf", "inf"}, {"overflow", "1e999"}, {"negative", "-1"}}) {
    const std::string error = tag == "negative" ? "--duration: expected a number >= 0, found -1"
                                                : "--duration: expected a finite number, found " + value;
    Case w = usage("world_duration_" + tag, "cgda-world", {"--config", world, "--duration", value}, error);
    w.setup = with_configs;
    c.push_back(std::move(w));
  }
  c.push_back(usage("world_duration_beyond_1e9_s", "cgda-world", {"--config", "w.toml", "--duration", "1e300"},
                    R"(--duration: expected at most 1000000000, found 1e300)"));
  c.push_back(usage("bench_duration_nan", "cgda-dds-bench", {"--duration", "nan"},
                    R"(--duration: expected a finite number, found nan)"));
  c.push_back(usage("bench_width_huge", "cgda-dds-bench", {"--width", "100000"}, R"(--width)"));
  c.push_back(usage("record_duration_nan", "cgda-record", {"--topic", "teo/rightArm/state", "--duration", "nan"},
                    R"(--duration: expected a finite number, found nan)"));
  c.push_back(usage("record_startup_timeout_inf", "cgda-record",
                    {"--features", "x.toml", "--startup-timeout", "inf"},
                    R"(--startup-timeout: expected a finite number, found inf)"));
  c.push_back(usage("echo_duration_nan", "cgda-echo", {"--list", "--duration", "nan"},
                    R"(--duration: expected a finite number, found nan)"));
  // T_min is checked by the library, before any demonstration is read (exit 1).
  c.push_back(Case{"generalize_tmin_nan", "cgda-generalize", {"--tmin", "nan", "d/*.txt:2"}, 1,
                   R"(T_min: expected a positive number of seconds, found nan)"});
  c.push_back(Case{"generalize_tmin_inf", "cgda-generalize", {"--tmin", "inf", "d/*.txt:2"}, 1,
                   R"(T_min: expected a positive number of seconds, found inf)"});
  // ---- integers on the command line
  c.push_back(usage("host_domain_2pow32", "cgda-host", {"--config", "x.toml", "--domain", "4294967296"}, R"(--domain)"));
  c.push_back(usage("host_seed_word", "cgda-host", {"--config", "x.toml", "--seed", "one"}, R"(--seed)"));
  Case reps = usage("experiment_repetitions_zero", "cgda-experiment",
                    {"--config", "x.toml", "--out", "o", "--repetitions", "0"}, R"(--repetitions)");
  reps.setup = [](const fs::path& dir) { write(dir, "x.toml", ""); };
  c.push_back(std::move(reps));
  // ---- long arguments: an excerpt, not the whole (an argument may be 128 KiB)
  c.push_back(usage("host_long_unknown_option", "cgda-host", {"--" + std::string(100000, 'y')},
                    "unknown option '--y{78}\u2026\\(100002 bytes\\)'"));
  c.push_back(usage("generalize_long_tmin", "cgda-generalize", {"--tmin", std::string(100000, '9') + "x", "d/*.txt:2"},
                    R"(--tmin)"));
  c.push_back(Case{"generalize_long_source",
                   "cgda-generalize",
                   {"--tmin", "1", std::string(100000, 'z')},
                   1,
                   "demonstration source 'z{80}\u2026\\(100000 bytes\\)': expected GLOB:FIELDS"});
  c.push_back(Case{"host_long_set_value",
                   "cgda-host",
                   {"--check", "--config", "configs/paint.toml", "--set", "action.dtw=" + std::string(100000, 'w')},
                   2,
                   "found \"w{80}\u2026\\(100000 bytes\\)\"",
                   with_configs});
  // ---- values that must never be taken silently (the second round)
  c.push_back(usage("estop_timeout_nan", "cgda-estop", {"--timeout", "nan"},
                    R"(--timeout: expected a finite number of seconds in \(0, 3600\], found nan)"));
  c.push_back(usage("estop_timeout_beyond_the_cap", "cgda-estop", {"--timeout", "1e10"},
                    R"(--timeout: expected a finite number of seconds in \(0, 3600\], found 1e10)"));
  for (const auto& [tag, value] : std::vector<std::pair<std::string, std::string>>{{"negative", "-1"},
                                                                                 {"beyond_int", "4294967299"}}) {
    c.push_back(Case{"host_set_shadowed_by_a_sub_table_" + tag,
                     "cgda-host",
                     {"--config", "configs/paint.toml", "--no-dds", "--quiet", "--set", "optimizer.tournament=" + value},
                     2,
                     R"(--set optimizer.tournament: expected an integer in \[3, 10000\], found )" + value,
                     with_configs});
  }
  c.push_back(Case{"host_key_in_a_table_and_its_sub_table",
                   "cgda-host",
                   {"--check", "--config", "configs/twice.toml"},
                   2,
                   R"(key 'optimizer.tournament': also given as 'optimizer.sst.tournament')",
                   [](const fs::path& dir) {
                     with_configs(dir);
                     write(dir, "configs/twice.toml", "extends = \"paint.toml\"\n[optimizer]\ntournament = 4\n");
                   }});
  c.push_back(Case{"experiment_strategy_twice",
                   "cgda-experiment",
                   {"--config", "configs/paint.toml", "--strategies", "oet,oet", "--out", "out"},
                   2,
                   R"('oet' is named twice)",
                   with_configs});
  c.push_back(Case{"experiment_set_seed_beside_first_seed",
                   "cgda-experiment",
                   {"--config", "configs/paint.toml", "--strategies", "oet", "--first-seed", "3", "--set",
                    "run.seed=5", "--out", "out"},
                   2,
                   R"(--set run.seed=5: the runs' seeds are --first-seed)",
                   with_configs});
  // ---- outputs: never destroyed
  // A refused run leaves an existing report as it was.
  c.push_back(Case{"refused_run_keeps_the_old_report",
                   "cgda-host",
                   toy_run({"--report", "report.json", "--set", "optimizer.population=4294967306"}),
                   2,
                   R"(--set optimizer.population: expected an integer in \[1, 10000\], found 4294967306)",
                   [](const fs::path& dir) {
                     toy_config(dir);
                     write(dir, "report.json", "{\"old\": true}\n");
                   }});
  c.push_back(Case{"report_onto_a_folder",
                   "cgda-host",
                   toy_run({"--report", "out"}),
                   kFails,
                   R"(out: .*(is a directory|is a folder|expected a regular file))",
                   [](const fs::path& dir) {
                     toy_config(dir);
                     write(dir, "out/keep.txt", "kept\n");
                   }});
  c.push_back(Case{"report_onto_a_fifo",
                   "cgda-host",
                   toy_run({"--report", "pipe"}),
                   kFails,
                   R"(pipe: .*(FIFO|expected a regular file))",
                   [](const fs::path& dir) {
                     toy_config(dir);
                     fifo(dir, "pipe");
                   }});
  // Onto a symlink: written through (the report in its target) or refused
  // with a message naming it; the link itself is never replaced.
  c.push_back(Case{"report_onto_a_symlink",
                   "cgda-host",
                   toy_run({"--report", "link.json"}),
                   kAny,
                   R"(^$|link.json: .*symbolic link)",
                   [](const fs::path& dir) {
                     toy_config(dir);
                     write(dir, "real/report.json", "old\n");
                     fs::create_symlink("real/report.json", dir / "link.json");
                   },
                   [](const fs::path& dir) {
                     EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.json")));
                     EXPECT_EQ(fs::read_symlink(dir / "link.json"), "real/report.json");
                     const std::string target = test::read_file(dir / "real/report.json");
                     EXPECT_TRUE(target == "old\n" || target.find("\"action\"") != std::string::npos) << target;
                     for (const auto& e : fs::directory_iterator(dir / "real"))
                       EXPECT_EQ(e.path().filename(), "report.json") << "a temporary file was left";
                     for (const auto& e : fs::directory_iterator(dir))
                       EXPECT_NE(e.path().extension(), ".tmp") << "a temporary file was left";
                   }});
  c.push_back(Case{"generalize_out_equal_to_an_input",
                   "cgda-generalize",
                   {"--tmin", "1", "--out", "d/1.txt", "d/*.txt:2"},
                   kFails,
                   R"(d/1.txt.*(is the input|is an input|equals an input))",
                   [](const fs::path& dir) {
                     write(dir, "d/1.txt", "0 0 1\n0 1 2\n0 2 3\n");
                     write(dir, "d/2.txt", "0 0 1\n0 1 2\n0 2 3\n");
                   },
                   {}});
  c.push_back(Case{"generalize_out_onto_a_folder",
                   "cgda-generalize",
                   {"--tmin", "1", "--out", "m", "d/*.txt:2"},
                   kFails,
                   R"(m: .*(is a directory|is a folder|expected a regular file))",
                   [](const fs::path& dir) {
                     write(dir, "d/1.txt", "0 0 1\n0 1 2\n0 2 3\n");
                     write(dir, "m/keep.txt", "kept\n");
                   }});
  c.push_back(Case{"generalize_refused_keeps_the_old_output",
                   "cgda-generalize",
                   {"--tmin", "1", "--out", "model.txt", "d/*.txt:2"},
                   1,
                   R"(d/1.txt:2: field 2: expected a finite number, found 'nan')",
                   [](const fs::path& dir) {
                     write(dir, "d/1.txt", "0 0 1\n0 1 nan\n");
                     write(dir, "model.txt", "old model\n");
                   }});
  // ---- Every tool's inputs through the one opener: a FIFO or a device is
  // refused by kind (it would hang the tool or fill its memory).
  const auto pipe = [](const fs::path& dir) { fifo(dir, "pipe"); };
  c.push_back(Case{"world_config_is_a_fifo", "cgda-world", {"--check", "--config", "pipe"}, 2,
                   R"(pipe: cannot read config file: it is a FIFO)", pipe});
  c.push_back(Case{"experiment_config_is_a_fifo", "cgda-experiment", {"--config", "pipe", "--out", "out"}, 2,
                   R"(pipe: cannot read config file: it is a FIFO)", pipe});
  c.push_back(Case{"probe_config_is_a_fifo", "cgda-probe", {"--config", "pipe", "--joints", "0,0,0"}, 2,
                   R"(pipe: cannot read config file: it is a FIFO)", pipe});
  c.push_back(Case{"recognize_model_is_a_fifo", "cgda-recognize", {"--model", "pipe", "--observed", "o.txt"}, 1,
                   R"(pipe: cannot read action model file: it is a FIFO)",
                   [pipe](const fs::path& dir) {
                     pipe(dir);
                     write(dir, "o.txt", "1\n2\n");
                   }});
  c.push_back(Case{"recognize_observed_is_dev_zero", "cgda-recognize", {"--model", "m.txt", "--observed", "/dev/zero"},
                   1, R"(/dev/zero: cannot read action model file: it is a character device)",
                   [](const fs::path& dir) { write(dir, "m.txt", "1\n2\n"); }});
  c.push_back(Case{"generalize_demonstration_is_dev_zero", "cgda-generalize", {"--tmin", "1", "/dev/zero:2"}, 1,
                   R"(/dev/zero: cannot read demonstration file: it is a character device)"});
  c.push_back(Case{"world_set_without_a_value", "cgda-world",
                   {"--check", "--config", "configs/paint-world.toml", "--set", "robot.max_velocity"}, 2,
                   R"(--set robot.max_velocity: expected KEY=VALUE)", with_configs});
  c.push_back(Case{"report_onto_the_urdf", "cgda-host",
                   {"--check", "--config", "configs/paint.toml", "--report", "configs/teo/teo.urdf"}, 2,
                   R"(configs/teo/teo.urdf: cannot write the run report: it is the input)", with_configs});
  // cgda-view's report and still: refused by kind, by content, and never
  // written over an input.
  c.push_back(Case{"view_report_is_dev_zero", "cgda-view",
                   {"--config", "configs/paint.toml", "--report", "/dev/zero", "--snapshot", "out.png"}, 2,
                   R"(/dev/zero: cannot read the run report: it is a character device)", with_configs});
  c.push_back(Case{"view_report_is_a_fifo", "cgda-view",
                   {"--config", "configs/paint.toml", "--report", "pipe", "--snapshot", "out.png"}, 2,
                   R"(pipe: cannot read the run report: it is a FIFO)", [pipe](const fs::path& dir) {
                     with_configs(dir);
                     pipe(dir);
                   }});
  c.push_back(Case{"view_report_is_not_json", "cgda-view",
                   {"--config", "configs/paint.toml", "--report", "r.json", "--snapshot", "out.png"}, 2,
                   R"(r.json: not a JSON document)", [](const fs::path& dir) {
                     with_configs(dir);
                     write(dir, "r.json", "{\"action\": ");
                   }});
  c.push_back(Case{"view_report_joint_is_nan", "cgda-view",
                   {"--config", "configs/paint.toml", "--report", "r.json", "--snapshot", "out.png"}, 2,
                   R"(r.json: key 'steps\[0\].joints_rad\[2\]': expected a finite number)", [](const fs::path& dir) {
                     with_configs(dir);
                     write(dir, "r.json",
                           R"({"action":"paint","strategy":"oet","steps":[{"goal":1,"joints_rad":[0,0,"nan",0,0,0,0,0]}]})");
                   }});
  c.push_back(Case{"view_snapshot_onto_the_urdf", "cgda-view",
                   {"--config", "configs/paint.toml", "--report", "r.json", "--snapshot", "configs/teo/teo.urdf"}, 2,
                   R"(configs/teo/teo.urdf: cannot write --snapshot: it is the input)", [](const fs::path& dir) {
                     with_configs(dir);
                     write(dir, "r.json", R"({"action":"paint","strategy":"oet","steps":[]})");
                   }});
  c.push_back(Case{"view_neither_report_nor_live", "cgda-view", {"--config", "configs/paint.toml"}, 2,
                   R"(give --report FILE \(a replay\) or --live)", with_configs});
  return c;
}

}  // namespace cgda::robustness
