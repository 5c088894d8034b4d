#!/usr/bin/env bash
# Writes a manifest of SHA-256 sums of every output surf2d makes from
# examples/ and examples/curves/: renders (every scheme, colour space, 8 and
# 16 bit, with and without limit projection), refined meshes of levels 1-3 in
# every format, conversions, and offset meshes (both solutions, exact and
# raster). A restructuring that must not change outputs is checked by
# comparing the manifests of the build before and after:
#
#   scripts/output-manifest.sh OLD_BUILD > /tmp/before.txt
#   scripts/output-manifest.sh NEW_BUILD > /tmp/after.txt
#   diff /tmp/before.txt /tmp/after.txt && echo identical
#
#   usage: scripts/output-manifest.sh [BUILD_DIR]   (default: build)
#   env:   SURF2D_MANIFEST_KEEP=DIR keeps the outputs in DIR
# Lines are "SHA256  NAME" for outputs and "exit=N  NAME" for commands that
# failed; stderr of each command is hashed too ("stderr" lines), so changed
# warnings show up as well.
set -uo pipefail
# The progress display (stderr, after a second of work) depends on the speed.
export SURF2D_PROGRESS=off

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-build}
case "$BUILD" in /*) ;; *) BUILD="$PWD/$BUILD" ;; esac
EXE="$BUILD/apps/surf2d"
if [ ! -x "$EXE" ]; then
  echo "output-manifest: $EXE not found; build first" >&2
  exit 1
fi
OUT=${SURF2D_MANIFEST_KEEP:-$(mktemp -d)}
mkdir -p "$OUT"
[ -z "${SURF2D_MANIFEST_KEEP:-}" ] && trap 'rm -rf "$OUT"' EXIT

# run NAME OUTPUT... -- ARGS...: runs surf2d ARGS, records the outputs' sums.
run() {
  local name=$1; shift
  local outs=()
  while [ "$1" != "--" ]; do outs+=("$1"); shift; done
  shift
  "$EXE" "$@" >"$OUT/$name.stdout" 2>"$OUT/$name.stderr"
  local rc=$?
  # Paths in messages differ between checkouts: strip the output directory.
  sed -i "s|$OUT/||g; s|$ROOT/||g" "$OUT/$name.stderr" "$OUT/$name.stdout"
  [ $rc -ne 0 ] && echo "exit=$rc  $name"
  for o in "${outs[@]}"; do
    if [ -f "$OUT/$o" ]; then
      echo "$(sha256sum <"$OUT/$o" | cut -c1-64)  $o"
    else
      echo "missing  $o"
    fi
  done
  echo "$(sha256sum <"$OUT/$name.stderr" | cut -c1-64)  $name.stderr"
  echo "$(sha256sum <"$OUT/$name.stdout" | cut -c1-64)  $name.stdout"
}

for mesh in "$ROOT"/examples/*.gmesh.json; do
  n=$(basename "$mesh" .gmesh.json)
  run "$n.render" "$n.png" -- render "$mesh" -o "$OUT/$n.png" --width 256
  run "$n.render16" "$n.16.png" -- render "$mesh" -o "$OUT/$n.16.png" --width 200 --16bit
  for scheme in ternary binary catmull-clark; do
    run "$n.$scheme.render" "$n.$scheme.png" -- render "$mesh" -o "$OUT/$n.$scheme.png" --width 160 --scheme $scheme
    run "$n.$scheme.interp" "$n.$scheme.interp.png" -- \
      render "$mesh" -o "$OUT/$n.$scheme.interp.png" --width 128 --scheme $scheme --interpolate-positions --levels 3
    for l in 1 2 3; do
      run "$n.$scheme.l$l" "$n.$scheme.l$l.obj" -- refine "$mesh" -o "$OUT/$n.$scheme.l$l.obj" --levels $l --scheme $scheme
    done
    run "$n.$scheme.limit" "$n.$scheme.limit.ply" -- \
      refine "$mesh" -o "$OUT/$n.$scheme.limit.ply" --levels 2 --scheme $scheme --limit --binary
  done
  for space in lab srgb linear; do
    run "$n.$space" "$n.$space.png" -- render "$mesh" -o "$OUT/$n.$space.png" --width 128 --space $space
  done
  run "$n.json" "$n.l2.gmesh.json" -- refine "$mesh" -o "$OUT/$n.l2.gmesh.json" --levels 2
  run "$n.off" "$n.l2.off" -- refine "$mesh" -o "$OUT/$n.l2.off" --levels 2
  run "$n.view" "$n.view.png" -- render "$mesh" -o "$OUT/$n.view.png" --width 100 --height 80 --view 10,10,60,50
  run "$n.check" -- check "$mesh"
  run "$n.convert" "$n.ply" -- convert "$mesh" "$OUT/$n.ply" --lossy
done

for drawing in "$ROOT"/examples/curves/*.json; do
  n=curves.$(basename "$drawing" .json)
  for s in 1 2; do
    run "$n.s$s" "$n.s$s.obj" -- offset "$drawing" --solution $s -o "$OUT/$n.s$s.obj"
    run "$n.s$s.json" "$n.s$s.json" -- offset "$drawing" --solution $s -o "$OUT/$n.s$s.json"
  done
  run "$n.s2r" "$n.s2r.obj" -- offset "$drawing" --solution 2 --raster -o "$OUT/$n.s2r.obj"
done
