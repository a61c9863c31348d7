// Configs and --set: integers beyond their range (checked in 64 bits before
// narrowing, quoted as written), NaN and infinity, genes.hold_deg, teo's
// limits against the URDF, robot.parts = [], TOML and `extends` errors.
#include "catalogue.h"

namespace cgda::robustness {
namespace {

// cgda-host --check on the copy of configs/PAINT with `extra` arguments.
Case check(std::string name, std::vector<std::string> extra, std::string error,
           std::string config = "configs/paint.toml") {
  std::vector<std::string> args = {"--check", "--config", config};
  args.insert(args.end(), extra.begin(), extra.end());
  return {std::move(name), "cgda-host", std::move(args), 2, std::move(error), with_configs};
}

// cgda-host --check on a config `text` written as configs/bad.toml, which
// may extend the others there.
Case check_file(std::string name, std::string text, std::string error) {
  return {std::move(name), "cgda-host", {"--check", "--config", "configs/bad.toml"}, 2, std::move(error),
          [text](const fs::path& dir) {
            with_configs(dir);
            write(dir, "configs/bad.toml", text);
          }};
}

}  // namespace

std::vector<Case> config_cases() {
  std::vector<Case> c;
  // ---- integers: range-checked in 64 bits, the value as written
  c.push_back(check("set_population_2pow32_plus_10", {"--set", "optimizer.population=4294967306"},
                    R"(--set optimizer.population: expected an integer in \[2, 10000\], found 4294967306)"));
  // A population that would make a stop slow (the first generation
  // evaluates all of it): past the cap.
  c.push_back(check("set_population_past_its_cap", {"--set", "optimizer.population=10001"},
                    R"(--set optimizer.population: expected an integer in \[2, 10000\], found 10001)"));
  c.push_back(check("set_otc_2pow32_plus_1", {"--set", "strategy.oet.otc=4294967297"},
                    R"(--set strategy.oet.otc: expected an integer in \[1, 1000000\], found 4294967297)"));
  c.push_back(check("set_population_int64_max", {"--set", "optimizer.population=9223372036854775807"},
                    R"(expected an integer in \[2, 10000\], found 9223372036854775807)"));
  c.push_back(check("set_population_beyond_int64", {"--set", "optimizer.population=99999999999999999999"},
                    R"(--set optimizer.population: expected an integer in the 64-bit range .*, found 99999999999999999999)"));
  c.push_back(check("set_population_negative", {"--set", "optimizer.population=-3"},
                    R"(expected an integer in \[2, 10000\], found -3)"));
  c.push_back(check("set_population_float", {"--set", "optimizer.population=10.5"},
                    R"(--set optimizer.population: expected an integer in \[2, 10000\], found float 10.5)"));
  c.push_back(check("set_population_word", {"--set", "optimizer.population=ten"},
                    R"(--set optimizer.population: expected an integer .*found string "ten")"));
  c.push_back(check("set_tournament_2pow31", {"--set", "optimizer.sst.tournament=2147483648"},
                    R"(--set optimizer.sst.tournament: expected an integer in \[3, 10000\], found 2147483648)"));
  c.push_back(check("set_tc_2pow32", {"--set", "strategy.tc=4294967296"},
                    R"(--set strategy.tc: expected an integer in \[0, 1000000\], found 4294967296)"));
  c.push_back(check("set_seed_negative", {"--set", "run.seed=-1"},
                    R"(--set run.seed: expected an integer in \[0, 9223372036854775807\], found -1)"));
  c.push_back(check("set_dds_domain_2pow32", {"--set", "dds.domain=4294967296"},
                    R"(--set dds.domain: expected an integer in \[0, 232\], found 4294967296)"));
  c.push_back(check_file("file_population_hex_2pow32",
                         "extends = \"paint.toml\"\n[optimizer]\npopulation = 0x10000000A\n",
                         R"(bad.toml:3:1: key 'optimizer.population': expected an integer in \[2, 10000\], found 0x10000000A)"));
  c.push_back(check_file("file_population_beyond_int64", "extends = \"paint.toml\"\n[optimizer]\npopulation = 99999999999999999999\n",
                         R"(bad.toml:3:.*TOML syntax error)"));
  // ---- NaN and infinity where a finite number is meant
  c.push_back(check("set_mutation_nan", {"--set", "optimizer.sst.mutation_probability=nan"},
                    R"(--set optimizer.sst.mutation_probability: expected a finite number, found float nan)"));
  c.push_back(check("set_mutation_inf", {"--set", "optimizer.sst.mutation_probability=inf"},
                    R"(--set optimizer.sst.mutation_probability: expected a finite number, found float inf)"));
  c.push_back(check("set_scales_nan", {"--set", "action.scales=[nan]"},
                    R"(--set action.scales: key 'action.scales\[0\]': expected a finite number, found float nan)"));
  c.push_back(check_file("file_gene_lower_nan",
                         "extends = \"paint.toml\"\n[genes]\njoints = [{ joint = \"r_shoulder_pitch\", lower_deg = nan }]\n",
                         R"(key 'genes.joints\[[0-9]+\].lower_deg': expected a finite number, found float nan)"));
  c.push_back(check("set_dds_announcement_inf", {"--set", "dds.announcement_period_s=-inf"},
                    R"(--set dds.announcement_period_s: expected a finite number, found float -inf)"));
  // ---- genes.hold_deg: against the joint limits and the genes
  c.push_back(check("hold_on_a_gene_joint", {"--set", "genes.hold_deg.r_elbow_pitch=10.0"},
                    R"(--set genes.hold_deg.r_elbow_pitch: joint 'r_elbow_pitch' is driven by gene 2)"));
  c.push_back(check("hold_beyond_the_joint_limit", {"--set", "genes.hold_deg.r_wrist_yaw=120.0"},
                    R"(--set genes.hold_deg.r_wrist_yaw: held value 120 deg is outside joint 'r_wrist_yaw''s limits \[-90.000, 90.000\] deg)"));
  c.push_back(check("hold_unknown_joint", {"--set", "genes.hold_deg.r_wrist_rol=1.0"},
                    R"(--set genes.hold_deg.r_wrist_rol: no joint named 'r_wrist_rol' in the model)"));
  c.push_back(check("hold_nan", {"--set", "genes.hold_deg.r_wrist_yaw=nan"},
                    R"(--set genes.hold_deg.r_wrist_yaw: expected a finite number, found float nan)"));
  c.push_back(check("hold_beyond_a_turn", {"--set", "genes.hold_deg.r_wrist_yaw=1000.0"},
                    R"(--set genes.hold_deg.r_wrist_yaw: expected a number in \[-360, 360\], found 1000)"));
  c.push_back(Case{"toy_hold_beyond_the_simulator_limit",
                   "cgda-host",
                   {"--check", "--config", "toy.toml", "--set", "simulator.limit_rad=0.05"},
                   2,
                   R"(key 'genes.hold_deg.j3': held value 5 deg is outside joint 'j3''s limits \[-2.865, 2.865\] deg)",
                   [](const fs::path& dir) { toy_config(dir); }});
  // ---- teo's limits against the URDF (configs/teo/teo.urdf)
  c.push_back(check("teo_upper_beyond_the_urdf",
                    {"--set", "robot.parts[1].upper=[1.221731, 0.261800, 1.308997, 2.0, 1.570797, 1.745330]"},
                    R"(key 'robot.parts\[1\].upper\[3\]': joint 'r_elbow_pitch': upper limit 2 rad lies beyond the URDF's 1.745329)",
                    "configs/paint-teo.toml"));
  c.push_back(check("teo_lower_beyond_the_urdf", {"--set", "robot.parts[0].lower=[-1.2, -1.577778]"},
                    R"(robot.parts\[0\].lower\[0\]': joint 'waist_yaw': lower limit -1.2 rad lies beyond the URDF's -1.03498)",
                    "configs/paint-teo.toml"));
  c.push_back(check("teo_joint_not_in_the_urdf",
                    {"--set", "robot.parts[0].joints=[\"waist_yaw\", \"waist_roll\"]"},
                    R"(--set robot.parts\[0\].joints: joint 'waist_roll' is not a movable joint of the URDF)",
                    "configs/paint-teo.toml"));
  c.push_back(check("teo_model_missing", {"--set", "robot.model=\"no-such.urdf\""},
                    R"(--set robot.model: file not found: .*no-such.urdf)", "configs/paint-teo.toml"));
  c.push_back(check("teo_model_not_a_urdf", {"--set", "robot.model=\"paint.toml\""},
                    R"(--set robot.model: .*paint.toml)", "configs/paint-teo.toml"));
  c.push_back(check("teo_max_velocity_nan", {"--set", "robot.max_velocity=nan"},
                    R"(--set robot.max_velocity: expected a finite number)", "configs/paint-teo.toml"));
  c.push_back(check("teo_limit_nan", {"--set", "robot.parts[0].lower=[nan, -1.577778]"},
                    R"(robot.parts\[0\].lower\[0\]': expected a finite number, found float nan)",
                    "configs/paint-teo.toml"));
  // ---- robot.parts = [] serves nothing
  c.push_back(check("teo_parts_empty", {"--set", "robot.parts=[]"},
                    R"(--set robot.parts: expected \[\[robot.parts\]\] tables)", "configs/paint-teo.toml"));
  c.push_back(Case{"world_parts_empty",
                   "cgda-world",
                   {"--config", "configs/paint-world.toml", "--set", "robot.parts=[]", "--duration", "0.5"},
                   2,
                   R"(cgda-world: error: --set robot.parts: expected \[\[robot.parts\]\] tables)",
                   with_configs});
  // ---- TOML, keys, extends
  c.push_back(check_file("toml_syntax_error", "[run]\nseed = = 1\n", R"(bad.toml:2:.*TOML syntax error)"));
  c.push_back(check_file("unknown_key_misspelt", "extends = \"paint.toml\"\n[optimizer]\npopulaton = 10\n",
                         R"(bad.toml:3:1: .*'populaton'.*did you mean 'population'\?)"));
  c.push_back(check_file("extends_outside_the_folder", "extends = \"../paint.toml\"\n",
                         R"(key 'extends': expected a file in the same folder, found '../paint.toml')"));
  c.push_back(Case{"extends_cycle",
                   "cgda-host",
                   {"--check", "--config", "a.toml"},
                   2,
                   R"(key 'extends': more than 8 levels \(a cycle\?\))",
                   [](const fs::path& dir) {
                     write(dir, "a.toml", "extends = \"b.toml\"\n");
                     write(dir, "b.toml", "extends = \"a.toml\"\n");
                   }});
  c.push_back(check("config_missing", {}, R"(configs/nothing.toml: cannot read config file: no such file)",
                    "configs/nothing.toml"));
  c.push_back(check("config_is_a_folder", {}, R"(configs/teo: cannot read config file: it is a folder)", "configs/teo"));
  c.push_back(check("set_without_a_value", {"--set", "optimizer.population"}, R"(--set optimizer.population)"));
  c.push_back(check("set_bad_key", {"--set", "optimizer..population=3"}, R"(--set optimizer..population=3: expected KEY=VALUE)"));
  return c;
}

}  // namespace cgda::robustness
