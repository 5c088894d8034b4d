#!/usr/bin/env bash
# Makes chapter 8-style pictures with `surf2d cornsweet --strokes` (and Fig. 8.2's
# shading curves on a photo with `surf2d shade --over`) from
# Debian's photographs (python3-skimage; scripts/install-deps.sh) and the
# stroke sets of examples/strokes/, as montages (input with its strokes |
# results) in OUT_DIR. Needs a build and /usr/bin/python3 with PIL.
#   usage: scripts/strokes-figures.sh OUT_DIR [BUILD_DIR]   (default build dir: build)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
OUT=${1:?usage: scripts/strokes-figures.sh OUT_DIR [BUILD_DIR]}
BUILD=${2:-$ROOT/build}
EXE="$BUILD/apps/surf2d"
SK=/usr/lib/python3/dist-packages/skimage/data
EX="$ROOT/examples/strokes"
[ -x "$EXE" ] || { echo "strokes-figures: $EXE not found; build first" >&2; exit 1; }
[ -d "$SK" ] || { echo "strokes-figures: $SK missing; run scripts/install-deps.sh" >&2; exit 1; }
mkdir -p "$OUT"
cs() { "$EXE" cornsweet "$@" -q; }
# Fig. 8.1 / 8.3 top: one edge stroke, three NURBS weights
for w in 0.4 0.8 1.6; do cs "$SK/camera.png" -o "$OUT/camera_w$w.png" --strokes "$EX/camera.svg" --lambda 2 --weight $w; done
cs "$SK/camera.png" -o "$OUT/camera_strokes.png" --strokes "$EX/camera.svg" --lambda 2 --debug "$OUT/camera_debug"
# Fig. 8.3 middle and bottom: a barrier and a texture stroke
cs "$SK/camera.png" -o "$OUT/camera_barrier_texture.png" --strokes "$EX/camera-barrier-texture.svg" --lambda 2 \
  --debug "$OUT/camera_bt_debug"
# Fig. 8.4: channels
cs "$SK/coffee.png" -o "$OUT/coffee_luminance.png" --strokes "$EX/coffee.svg" --lambda 3 --debug "$OUT/coffee_debug"
for ch in chroma saturation grey; do cs "$SK/coffee.png" -o "$OUT/coffee_$ch.png" --strokes "$EX/coffee.svg" --lambda 3 --channel $ch; done
cs "$SK/coffee.png" -o "$OUT/coffee_rgb.png" --strokes "$EX/coffee-gold.svg" --lambda 3 --channel rgb
# Fig. 8.6: an extreme enhancement masked by artistic filters
for f in stylization oil pencil-colour; do cs "$SK/coffee.png" -o "$OUT/coffee_$f.png" --strokes "$EX/coffee.svg" --lambda 8 --filter $f; done
cs "$SK/coffee.png" -o "$OUT/coffee_extreme.png" --strokes "$EX/coffee.svg" --lambda 8
# Fig. 8.2: the picked edges as shading curves over the photo (shade --over, with chapter 7's side correction)
cs "$SK/coffee.png" -o "$OUT/coffee_cs_for_curves.png" --strokes "$EX/coffee.svg" --shading-curves "$OUT/coffee_curves.json"
"$EXE" shade "$OUT/coffee_curves.json" --over "$SK/coffee.png" -o "$OUT/coffee_shading_curves.png" 2>/dev/null
/usr/bin/python3 - "$OUT" "$SK" <<'PY'
import sys
from PIL import Image
out, sk = sys.argv[1], sys.argv[2]
def montage(name, files, cols):
    ims = [Image.open(f).convert("RGB") for f in files]
    w, h = ims[0].size
    rows = (len(ims) + cols - 1) // cols
    m = Image.new("RGB", (w * cols, h * rows), (255, 255, 255))
    for k, im in enumerate(ims):
        m.paste(im, ((k % cols) * w, (k // cols) * h))
    m.save(f"{out}/{name}", quality=88)
montage("strokes_weights.jpg", [f"{out}/camera_debug/strokes.png"] + [f"{out}/camera_w{w}.png" for w in ("0.4", "0.8", "1.6")], 4)
montage("strokes_barrier_texture.jpg", [f"{out}/camera_bt_debug/strokes.png", f"{out}/camera_barrier_texture.png",
        f"{out}/camera_debug/depth.png", f"{out}/camera_bt_debug/depth.png"], 2)
montage("strokes_channels.jpg", [f"{out}/coffee_debug/strokes.png", f"{out}/coffee_luminance.png", f"{out}/coffee_rgb.png",
        f"{out}/coffee_chroma.png", f"{out}/coffee_saturation.png", f"{out}/coffee_grey.png"], 3)
montage("strokes_shading_curves.jpg", [f"{out}/coffee_debug/strokes.png", f"{out}/coffee_shading_curves.png"], 2)
montage("strokes_filters.jpg", [f"{sk}/coffee.png", f"{out}/coffee_extreme.png", f"{out}/coffee_stylization.png",
        f"{out}/coffee_oil.png"], 2)
PY
echo "strokes-figures: $OUT/strokes_{weights,barrier_texture,channels,shading_curves,filters}.jpg"
