#!/usr/bin/env bash
# The out-of-tree plugin test: install cgda into a temporary prefix, build
# the templates of docs/plugin-template (random_search, an optimizer;
# ee_distance, a feature) against the installed package only, run their
# tests, and run the installed cgda-host with configs that use them.
# usage: out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
# The installed host publishes its run on DDS: a domain of its own (docs/topics.md).
export CGDA_DOMAIN=161
unset CGDA_PLUGIN_PATH

fail() { echo "out-of-tree: $*" >&2; exit 1; }

echo "== install into $prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
for f in include/cgda/plugin.h include/cgda/kinematics.h include/cgda/world_object.h include/cgda/dds/participant.h include/cgda/msg/joint_state.h \
         lib/cmake/cgda/cgdaConfig.cmake lib/cmake/cgda/CgdaPlugin.cmake share/cgda/idl/joint_state.idl \
         share/cgda/configs/paint.toml bin/cgda-host bin/cgda-generalize bin/cgda-echo; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
ls "$prefix"/lib/libcgda.so* >/dev/null || fail "the install lacks libcgda"
for p in simbody painted_area ee_position wrench_axis sst de fte ie iet oet simulated teo; do
  [ -e "$prefix/lib/cgda/plugins/libcgda_plugin_$p.so" ] || fail "the install lacks the reference plugin $p"
done
[ -z "$(ls "$prefix"/lib/cgda/plugins | grep -E 'test|badabi|norecord|toy' || true)" ] ||
  fail "test plugins were installed: $(ls "$prefix"/lib/cgda/plugins)"

echo "== every installed library and app finds what it links, in the prefix or the system"
for f in "$prefix"/lib/cgda/plugins/*.so "$prefix"/bin/*; do
  missing=$(ldd "$f" | grep 'not found' || true)
  [ -z "$missing" ] || fail "$f: $missing"
  # cgda's own libraries must come from the prefix, never from the build tree.
  ldd "$f" | grep -E 'libcgda[a-z_]*\.so' | grep -v "$prefix" && fail "$f links cgda outside the prefix"
done

echo "== the installed host finds the installed plugins (and no others)"
"$prefix/bin/cgda-host" --list-plugins >"$work/installed.txt"
grep -E '^optimizer +sst ' "$work/installed.txt" >/dev/null || fail "the installed host lists no sst: $(cat "$work/installed.txt")"
if grep -v "$prefix/lib/cgda/plugins/" "$work/installed.txt"; then fail "plugins listed from outside the prefix"; fi

echo "== build the plugin template against the installed package"
cp -r "$source/docs/plugin-template/random_search" "$work/plugin"
cmake -S "$work/plugin" -B "$work/plugin/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" ||
  { cat "$work/configure.log"; fail "the template does not configure"; }
cmake --build "$work/plugin/build" -j2 >"$work/build.log" || { cat "$work/build.log"; fail "the template does not build"; }
plugin_dir=$work/plugin/build
[ -e "$plugin_dir/libcgda_plugin_random_search.so" ] || fail "the template built no libcgda_plugin_random_search.so"

echo "== the template's own test"
"$plugin_dir/random_search_test"

echo "== a plugin that misses a symbol fails at link time"
mkdir -p "$work/broken"
cat >"$work/broken/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(broken LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cgda REQUIRED)
cgda_add_plugin(broken feature broken.cc)
EOF
cat >"$work/broken/broken.cc" <<'EOF'
#include <cgda/feature.h>
#include <cgda/plugin.h>
double nowhere_defined();  // declared, defined by nobody
namespace {
class Broken final : public cgda::Feature {
 public:
  explicit Broken(const cgda::Config&) {}
  static cgda::PluginDescription describe() { return {"broken on purpose", {}, {}}; }
  std::vector<std::string> names() const override { return {"broken"}; }
  void extract(const cgda::SensorData&, std::span<double> out, cgda::WorldEstimate&) const override {
    out[0] = nowhere_defined();
  }
};
}  // namespace
CGDA_PLUGIN(Feature, Broken, "broken", "0.0.1")
EOF
cmake -S "$work/broken" -B "$work/broken/build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
if cmake --build "$work/broken/build" >"$work/broken.log" 2>&1; then fail "a plugin with an undefined symbol linked"; fi
grep -q 'nowhere_defined' "$work/broken.log" || { cat "$work/broken.log"; fail "the link failed for another reason"; }

echo "== a wrong plugin kind is refused at configure time"
sed -i 's/cgda_add_plugin(broken feature/cgda_add_plugin(broken featur/' "$work/broken/CMakeLists.txt"
if cmake -S "$work/broken" -B "$work/broken/build2" -DCMAKE_PREFIX_PATH="$prefix" >"$work/kind.log" 2>&1; then
  fail "cgda_add_plugin accepted the kind 'featur'"
fi
grep -q "kind 'featur' is not one of" "$work/kind.log" || { cat "$work/kind.log"; fail "no message about the kind"; }

echo "== a kind that differs from the source's CGDA_PLUGIN line is refused at configure time"
sed -i 's/cgda_add_plugin(broken featur/cgda_add_plugin(broken optimizer/' "$work/broken/CMakeLists.txt"
if cmake -S "$work/broken" -B "$work/broken/build3" -DCMAKE_PREFIX_PATH="$prefix" >"$work/kind2.log" 2>&1; then
  fail "cgda_add_plugin(broken optimizer) accepted a source declaring a Feature"
fi
grep -q 'declares CGDA_PLUGIN(Feature' "$work/kind2.log" && grep -q 'must match' "$work/kind2.log" || { cat "$work/kind2.log"; fail "no message about the mismatch"; }

echo "== cgda::dds: a DDS user built against the installed package"
mkdir -p "$work/dds_user"
cat >"$work/dds_user/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(dds_user LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cgda REQUIRED)
if(NOT TARGET cgda::dds)
  message(FATAL_ERROR "find_package(cgda) gave no cgda::dds")
endif()
add_executable(dds_user dds_user.cc)
target_link_libraries(dds_user PRIVATE cgda::dds)
CMAKE
cat >"$work/dds_user/dds_user.cc" <<'CXX'
#include <iostream>
#include <cgda/dds/participant.h>
#include <cgda/msg/joint_state.h>
int main() {
  cgda::msg::JointState state;
  state.names().push_back("r_elbow_pitch");
  std::cout << cgda::dds::resolve_domain_id(7) << " " << state.names().size() << "\n";
}
CXX
cmake -S "$work/dds_user" -B "$work/dds_user/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >"$work/dds_user.log" 2>&1 &&
  cmake --build "$work/dds_user/build" >>"$work/dds_user.log" 2>&1 || { cat "$work/dds_user.log"; fail "the DDS user does not build"; }
[ "$("$work/dds_user/build/dds_user")" = "7 1" ] || fail "the DDS user printed $("$work/dds_user/build/dds_user")"

echo "== the installed host lists it"
CGDA_PLUGIN_PATH=$plugin_dir "$prefix/bin/cgda-host" --list-plugins | tee "$work/list.txt"
grep -E '^optimizer +random_search ' "$work/list.txt" >/dev/null || fail "random_search not listed"

echo "== the installed host runs paint with it"
configs=$prefix/share/cgda/configs
# paint.toml with its [optimizer] table (and [optimizer.sst]) replaced by one for the new plugin
# (written beside it, so that its relative paths still resolve), as
# docs/quickstart.md does.
awk '/^\[optimizer[].]/{skip=1; next} /^\[/{skip=0} !skip' "$configs/paint.toml" >"$configs/my-paint.toml"
printf '\n[optimizer]\nplugin = "random_search"\nsamples = 10\n' >>"$configs/my-paint.toml"
CGDA_PLUGIN_PATH=$plugin_dir "$prefix/bin/cgda-host" --config "$configs/my-paint.toml" --check | tee "$work/check.txt"
grep -E "optimizer +random_search +1\.0\.0 +$plugin_dir/libcgda_plugin_random_search\.so" "$work/check.txt" >/dev/null ||
  fail "--check did not load random_search from the template's build"
grep -E "strategy +oet .*$prefix/lib/cgda/plugins/libcgda_plugin_oet\.so" "$work/check.txt" >/dev/null ||
  fail "--check did not load oet from the prefix"
CGDA_PLUGIN_PATH=$plugin_dir "$prefix/bin/cgda-host" --config "$configs/my-paint.toml" \
  --report "$work/report.json" --quiet
grep -q '"strategy": *"oet"' "$work/report.json" || fail "the report names no strategy: $(head -c 400 "$work/report.json")"
grep -q '"steps"' "$work/report.json" || fail "the report has no steps"
echo "== the feature template (ee_distance): built against the installed package, with its test"
cp -r "$source/docs/plugin-template/ee_distance" "$work/ee_distance"
cmake -S "$work/ee_distance" -B "$work/ee_distance/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/ee_configure.log" 2>&1 || { cat "$work/ee_configure.log"; fail "ee_distance does not configure"; }
cmake --build "$work/ee_distance/build" -j2 >"$work/ee_build.log" 2>&1 || { cat "$work/ee_build.log"; fail "ee_distance does not build"; }
ee_dir=$work/ee_distance/build
[ -e "$ee_dir/libcgda_plugin_ee_distance.so" ] || fail "the template built no libcgda_plugin_ee_distance.so"
"$ee_dir/ee_distance_test"

echo "== the installed host runs OET with it from the copied folder: the plugin serves the mind, every goal reached"
# The copy names TEO's model and the reach world as cgda:teo/teo.urdf and
# cgda:worlds/reach.toml: the installed ones, wherever the folder is.
ee_config=$work/ee_distance/ee-distance.toml
CGDA_PLUGIN_PATH=$ee_dir "$prefix/bin/cgda-host" --config "$ee_config" --check | tee "$work/ee_check.txt"
grep -E "feature +ee_distance +1\.0\.0 +$ee_dir/libcgda_plugin_ee_distance\.so" "$work/ee_check.txt" >/dev/null ||
  fail "--check did not load ee_distance from the template's build"
grep -E "mind +ee_distance +by feature plugin 'ee_distance'" "$work/ee_check.txt" >/dev/null ||
  fail "--check does not say that ee_distance serves the mind itself"
CGDA_PLUGIN_PATH=$ee_dir "$prefix/bin/cgda-host" --config "$ee_config" --report "$work/ee.json" --quiet
python3 - "$work/ee.json" <<'PY' || fail "the ee_distance run did not reach its final goal"
import json, sys
r = json.load(open(sys.argv[1]))
print(f"ee-distance: {r['goals_reached']} of {r['n_goals']} goals, {len(r['steps'])} moves, "
      f"distance {r['steps'][0]['features'][0]:.4f} -> {r['steps'][-1]['features'][0]:.4f} m")
sys.exit(0 if r["goals"][-1]["reached"] and r["steps"][-1]["features"][0] < r["steps"][0]["features"][0] else 1)
PY
echo "== a moved prefix: a program built against it finds the plugins installed with its libcgda"
mkdir -p "$work/lister"
cat >"$work/lister/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(lister LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cgda REQUIRED)
add_executable(lister lister.cc)
target_link_libraries(lister PRIVATE cgda::cgda)
CMAKE
cat >"$work/lister/lister.cc" <<'CXX'
#include <iostream>
#include <cgda/plugin.h>
int main() {
  for (const auto& p : cgda::PluginLoader().list()) std::cout << p.name << " " << p.library.string() << "\n";
}
CXX
cmake -S "$work/lister" -B "$work/lister/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >"$work/lister.log" 2>&1 &&
  cmake --build "$work/lister/build" >>"$work/lister.log" 2>&1 || { cat "$work/lister.log"; fail "the lister does not build"; }
moved=$work/moved-prefix
mv "$prefix" "$moved"
LD_LIBRARY_PATH=$moved/lib CGDA_PLUGIN_PATH= "$work/lister/build/lister" >"$work/moved.txt"
grep -E "^oet $moved/lib/cgda/plugins/libcgda_plugin_oet\.so$" "$work/moved.txt" >/dev/null ||
  fail "the program against the moved prefix did not find its oet: $(cat "$work/moved.txt")"
if grep -v " $moved/lib/cgda/plugins/" "$work/moved.txt"; then fail "plugins from outside the moved prefix (above)"; fi
CGDA_PLUGIN_PATH= "$moved/bin/cgda-host" --config "$moved/share/cgda/configs/paint.toml" --check >"$work/moved_check.txt" ||
  fail "the moved prefix's cgda-host does not check paint: $(cat "$work/moved_check.txt")"
grep -E "strategy +oet .*$moved/lib/cgda/plugins/libcgda_plugin_oet\.so" "$work/moved_check.txt" >/dev/null ||
  fail "the moved cgda-host did not load oet from the moved prefix"
echo "== the copied template folder runs against the moved prefix: its cgda: paths are the moved prefix's"
CGDA_PLUGIN_PATH=$ee_dir "$moved/bin/cgda-host" --config "$ee_config" --check >"$work/moved_ee_check.txt" ||
  fail "the copied ee-distance.toml does not check against the moved prefix: $(cat "$work/moved_ee_check.txt")"
# Without the moved prefix's TEO model, the copy says that file is missing.
mv "$moved/share/cgda/configs/teo" "$work/teo-aside"
if CGDA_PLUGIN_PATH=$ee_dir "$moved/bin/cgda-host" --config "$ee_config" --check >"$work/moved_ee_missing.txt" 2>&1; then
  fail "ee-distance.toml checked without the moved prefix's TEO model"
fi
grep -F "file not found: $moved/share/cgda/configs/teo/teo.urdf" "$work/moved_ee_missing.txt" >/dev/null ||
  fail "cgda:teo/teo.urdf is not the moved prefix's: $(cat "$work/moved_ee_missing.txt")"
mv "$work/teo-aside" "$moved/share/cgda/configs/teo"
CGDA_PLUGIN_PATH=$ee_dir "$moved/bin/cgda-host" --config "$ee_config" --report "$work/moved_ee.json" --quiet ||
  fail "the copied ee-distance.toml does not run against the moved prefix"
echo "out-of-tree plugin: ok"
