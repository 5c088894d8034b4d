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
# Fig. 8.5: shade and light added to the shading of an intrinsic image. No
# intrinsic data set ships with Debian, so the pair is made here, Retinex-style:
# S = the photo's linear luminance blurred (sigma 12 px), R = I / S per linear
# channel (an illustration of the command, not a real decomposition).
/usr/bin/python3 - "$SK/coffee.png" "$OUT" <<'PY'
import sys
import numpy as np
from PIL import Image
from scipy.ndimage import gaussian_filter
src, out = sys.argv[1], sys.argv[2]
a = np.asarray(Image.open(src).convert("RGB")).astype(np.float64) / 255.0
lin = np.where(a <= 0.04045, a / 12.92, ((a + 0.055) / 1.055) ** 2.4)
Y = 0.2126 * lin[..., 0] + 0.7152 * lin[..., 1] + 0.0722 * lin[..., 2]
S = np.clip(gaussian_filter(Y, 12), 1e-3, 0.5) * 2
R = np.clip(lin / S[..., None], 0, 1)
enc = lambda x: np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.clip(x, 0, 1) ** (1 / 2.4) - 0.055)
Image.fromarray((enc(R) * 255 + 0.5).astype(np.uint8)).save(f"{out}/intrinsic_R.png")
Image.fromarray((enc(np.repeat(S[..., None], 3, 2)) * 255 + 0.5).astype(np.uint8)).save(f"{out}/intrinsic_S.png")
PY
"$EXE" intrinsic -r "$OUT/intrinsic_R.png" -s "$OUT/intrinsic_S.png" -c "$OUT/coffee_curves.json" --mode add \
  -o "$OUT/intrinsic_RS2.png" --shading-out "$OUT/intrinsic_S2.png" 2>/dev/null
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
montage("strokes_intrinsic.jpg", [f"{out}/intrinsic_R.png", f"{out}/intrinsic_S.png", f"{out}/intrinsic_S2.png",
        f"{out}/intrinsic_RS2.png"], 2)
# The README's three pictures (docs/images/), 1200 px wide.
def strip(name, files, cols, width=1200):
    ims = [Image.open(f).convert("RGB") for f in files]
    tw = width // cols
    ims = [im.resize((tw, round(im.size[1] * tw / im.size[0])), Image.LANCZOS) for im in ims]
    th = max(im.size[1] for im in ims)
    rows = (len(ims) + cols - 1) // cols
    m = Image.new("RGB", (tw * cols, th * rows), (255, 255, 255))
    for k, im in enumerate(ims):
        m.paste(im, ((k % cols) * tw, (k // cols) * th))
    m.save(f"{out}/{name}", quality=85)
strip("readme_strokes_camera.jpg", [f"{out}/camera_debug/strokes.png", f"{out}/camera_w0.4.png", f"{out}/camera_w1.6.png",
      f"{out}/camera_bt_debug/strokes.png", f"{out}/camera_barrier_texture.png"], 5)
strip("readme_strokes_coffee.jpg", [f"{out}/coffee_debug/strokes.png", f"{out}/coffee_luminance.png", f"{out}/coffee_rgb.png",
      f"{out}/coffee_chroma.png", f"{out}/coffee_saturation.png", f"{out}/coffee_grey.png"], 3)
strip("readme_strokes_effects.jpg", [f"{out}/coffee_shading_curves.png", f"{out}/coffee_extreme.png",
      f"{out}/coffee_stylization.png", f"{out}/intrinsic_R.png", f"{out}/intrinsic_S2.png", f"{out}/intrinsic_RS2.png"], 3)
PY
echo "strokes-figures: $OUT/strokes_{weights,barrier_texture,channels,shading_curves,filters,intrinsic}.jpg; README: $OUT/readme_strokes_{camera,coffee,effects}.jpg"
