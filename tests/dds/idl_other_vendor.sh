#!/usr/bin/env bash
# The IDL is standard: another vendor's IDL compiler (Eclipse Cyclone DDS's
# idlc) accepts every file as it is, and the C it generates compiles.
# usage: idl_other_vendor.sh IDL_DIR
set -euo pipefail
idl_dir=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for f in "$idl_dir"/*.idl; do
  idlc -I "$idl_dir" -o "$out" "$f" 2>"$out/idlc.log" || { cat "$out/idlc.log"; echo "idlc rejected $f"; exit 1; }
done
for c in "$out"/*.c; do
  cc -std=c11 -Wall -Werror -c -I "$out" "$c" -o "${c%.c}.o" || { echo "generated C of $(basename "$c") does not compile"; exit 1; }
done
echo "$(ls "$idl_dir"/*.idl | wc -l) IDL files compiled with $(idlc -v 2>&1 | head -1)"
