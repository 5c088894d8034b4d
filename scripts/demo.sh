#!/usr/bin/env bash
# Renders every examples/*.gmesh.json with the built `surf2d` into
# out/NAME.png and every examples/shading/ drawing into out/shading_NAME.png,
# then lays them out in one contact sheet, out/gallery.png.
#   usage: scripts/demo.sh [BUILD_DIR]      (default: build)
#   env:   SURF2D_DEMO_WIDTH (default 512), SURF2D_DEMO_OUT (default <repo>/out)
# Exits non-zero when any render (or the contact sheet) fails.
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-build}
case "$BUILD" in /*) ;; *) BUILD="$PWD/$BUILD" ;; esac
EXE="$BUILD/apps/surf2d"
OUT=${SURF2D_DEMO_OUT:-$ROOT/out}
WIDTH=${SURF2D_DEMO_WIDTH:-512}

if [ ! -x "$EXE" ]; then
  echo "demo: $EXE not found; build first (make build, or cmake --build $BUILD --target surf2d)" >&2
  exit 1
fi
mkdir -p "$OUT" || exit 1

shopt -s nullglob
meshes=("$ROOT"/examples/*.gmesh.json)
if [ ${#meshes[@]} -eq 0 ]; then
  echo "demo: no examples/*.gmesh.json found under $ROOT" >&2
  exit 1
fi

failed=0
images=()
for mesh in "${meshes[@]}"; do
  name=$(basename "$mesh" .gmesh.json)
  png="$OUT/$name.png"
  start=$(date +%s.%N)
  if "$EXE" render "$mesh" -o "$png" --width "$WIDTH"; then
    end=$(date +%s.%N)
    awk -v n="$name" -v p="$png" -v a="$start" -v b="$end" 'BEGIN { printf "demo: %-10s -> %s (%.2f s)\n", n, p, b - a }'
    images+=("$png")
  else
    echo "demo: rendering $mesh failed" >&2
    failed=1
  fi
done

# Extra views: the crease sharpness shows best without the interpolating
# ternary step, so creases.gmesh.json is also rendered with plain Catmull-Clark.
if [ -f "$ROOT/examples/creases.gmesh.json" ]; then
  png="$OUT/creases_catmull-clark.png"
  if "$EXE" render "$ROOT/examples/creases.gmesh.json" -o "$png" --width "$WIDTH" --scheme catmull-clark; then
    echo "demo: creases (catmull-clark) -> $png"
    images+=("$png")
  else
    echo "demo: rendering creases with --scheme catmull-clark failed" >&2
    failed=1
  fi
fi

# Shading curves (examples/shading/*.json, *.svg; docs/shading.md).
for drawing in "$ROOT"/examples/shading/*.json "$ROOT"/examples/shading/*.svg; do
  name=shading_$(basename "${drawing%.*}")
  png="$OUT/$name.png"
  start=$(date +%s.%N)
  if "$EXE" shade "$drawing" -o "$png"; then
    end=$(date +%s.%N)
    awk -v n="$name" -v p="$png" -v a="$start" -v b="$end" 'BEGIN { printf "demo: %-24s -> %s (%.2f s)\n", n, p, b - a }'
    images+=("$png")
  else
    echo "demo: shading $drawing failed" >&2
    failed=1
  fi
done

if [ ${#images[@]} -gt 0 ]; then
  if "$EXE" montage "$OUT/gallery.png" "${images[@]}" --tile 256 --columns 5; then
    echo "demo: contact sheet -> $OUT/gallery.png"
  else
    echo "demo: the contact sheet failed" >&2
    failed=1
  fi
fi
exit $failed
