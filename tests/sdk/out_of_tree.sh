#!/usr/bin/env bash
# usage: out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

echo "== install into $prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null

echo "== build the plugin template against the installed package"
cp -r "$source/docs/plugin-template" "$work/plugin"
cmake -S "$work/plugin" -B "$work/plugin/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/plugin/build" -j2 >/dev/null
plugin_dir=$(dirname "$(find "$work/plugin/build" -name 'libcgda_plugin_random_search.so' | head -1)")
[ -n "$plugin_dir" ] || { echo "the template built no plugin library"; exit 1; }

echo "== the template's own test"
"$work/plugin/build/random_search_test"

echo "== the installed host lists it"
CGDA_PLUGIN_PATH=$plugin_dir "$prefix/bin/cgda-host" --list-plugins | tee "$work/list.txt"
grep -E 'optimizer +random_search' "$work/list.txt" >/dev/null

echo "== the installed host runs paint with it"
configs=$prefix/share/cgda/configs
# paint.toml with its [optimizer] table replaced by one for the new plugin
# (written beside it, so that its relative paths still resolve).
awk '/^\[optimizer\]/{skip=1; next} /^\[/{skip=0} !skip' "$configs/paint.toml" >"$configs/paint-random.toml"
printf '\n[optimizer]\nplugin = "random_search"\nsamples = 10\n' >>"$configs/paint-random.toml"
CGDA_PLUGIN_PATH=$plugin_dir "$prefix/bin/cgda-host" --config "$configs/paint-random.toml" \
  --report "$work/report.json" --quiet
grep -q '"strategy"' "$work/report.json"
grep -q '"steps"' "$work/report.json"
echo "out-of-tree plugin: ok"
