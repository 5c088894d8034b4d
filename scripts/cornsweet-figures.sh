#!/usr/bin/env bash
# Makes the Cornsweet figures of README.md and docs/cornsweet.md from
# Debian's photographs (python3-skimage, opencv-doc; scripts/install-deps.sh)
# and one synthetic image: before / after crops of every method, and scan-line
# plots. Needs a build (default: build) and /usr/bin/python3 with PIL for the
# montages.
#   usage: scripts/cornsweet-figures.sh [BUILD_DIR] [OUT_DIR]   (default: build docs/images)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/docs/images}
EXE="$BUILD/apps/surf2d"
SK=/usr/lib/python3/dist-packages/skimage/data
[ -x "$EXE" ] || { echo "cornsweet-figures: $EXE not found; build first" >&2; exit 1; }
[ -d "$SK" ] || { echo "cornsweet-figures: $SK missing; run scripts/install-deps.sh" >&2; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"

# a synthetic scene like the dissertation's Fig. 7.9: a straight edge, a
# narrow bar and a disk, bright on dark, and a near-white square on grey
/usr/bin/python3 - "$TMP/scene.png" <<'PY'
import sys
from PIL import Image, ImageDraw
im = Image.new("RGB", (480, 240), (70, 70, 70))
d = ImageDraw.Draw(im)
d.rectangle([0, 0, 110, 239], fill=(150, 150, 150))      # a straight edge at x = 110
d.rectangle([170, 30, 181, 209], fill=(150, 150, 150))   # a narrow bar, 12 px wide
d.ellipse([250, 70, 350, 170], fill=(150, 150, 150))     # a disk
d.rectangle([395, 60, 455, 180], fill=(245, 245, 245))   # near white
im.save(sys.argv[1])
PY

run() {  # run IN OUT PLOT ROW ARGS...
  local in=$1 out=$2 plot=$3 row=$4; shift 4
  "$EXE" cornsweet "$in" -o "$out" --compare cornsweet,unsharp,local-laplacian --plot "$plot" --row "$row" -q "$@" >"$out.measures"
}
run "$TMP/scene.png" "$TMP/scene_cs.png" "$OUT/cornsweet_scene_row120.svg" 120 --sigma 40
run "$SK/astronaut.png" "$TMP/astronaut_cs.png" "$OUT/cornsweet_astronaut_row70.svg" 70
for m in unsharp local-laplacian; do
  "$EXE" cornsweet "$TMP/scene.png" -o "$TMP/scene_$m.png" --method $m --sigma 40 -q
  "$EXE" cornsweet "$SK/astronaut.png" -o "$TMP/astronaut_$m.png" --method $m -q
  "$EXE" cornsweet "$SK/coffee.png" -o "$TMP/coffee_$m.png" --method $m -q
done
"$EXE" cornsweet "$SK/coffee.png" -o "$TMP/coffee_cs.png" -q

# montages: input | cornsweet | unsharp | local Laplacian, one row per image
/usr/bin/python3 - "$TMP" "$OUT" "$SK" <<'PY'
import sys
from PIL import Image, ImageDraw
tmp, out, sk = sys.argv[1:4]
rows = [("scene", f"{tmp}/scene.png", (0, 0, 480, 240)),
        ("astronaut", f"{sk}/astronaut.png", (120, 0, 360, 180)),
        ("coffee", f"{sk}/coffee.png", (150, 0, 450, 225))]
W = 240
tiles = []
for name, src, box in rows:
    ims = [Image.open(src).convert("RGB")] + [Image.open(f"{tmp}/{name}_{m}.png").convert("RGB")
                                            for m in ("cs", "unsharp", "local-laplacian")]
    crops = [im.crop(box) for im in ims]
    h = round(W * (box[3] - box[1]) / (box[2] - box[0]))
    tiles.append([c.resize((W, h), Image.LANCZOS) for c in crops])
labels = ["input", "Cornsweet surfaces", "unsharp mask", "local Laplacian"]
H = sum(t[0].size[1] for t in tiles) + 22
sheet = Image.new("RGB", (4 * W + 6, H), "white")
d = ImageDraw.Draw(sheet)
for k, l in enumerate(labels):
    d.text((k * (W + 2) + 4, 4), l, fill=(0, 0, 0))
y = 22
for t in tiles:
    for k, im in enumerate(t):
        sheet.paste(im, (k * (W + 2), y))
    y += t[0].size[1]
sheet.save(f"{out}/cornsweet_compare.jpg", quality=88)
PY
cat "$TMP"/*.measures
echo "cornsweet-figures: wrote $OUT/cornsweet_compare.jpg, cornsweet_scene_row120.svg, cornsweet_astronaut_row70.svg"
