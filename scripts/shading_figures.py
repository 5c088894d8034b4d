#!/usr/bin/python3
"""Figures of the README's shading-curve section (docs/images/shading_*.png).

    /usr/bin/python3 scripts/shading_figures.py BUILD_DIR

Renders examples/shading/ with BUILD_DIR/apps/surf2d shade (flat and shaded),
lays out before/after pairs, and plots the luminance change S along a
vertical scan line of each panel of fig5_13_profiles.json against the cubic
B-spline section of its control column (the reference of
tests/shading/test_profile.cpp). Needs numpy, PIL and matplotlib (Debian's
python3-numpy, python3-pil, python3-matplotlib)."""
import json, os, subprocess, sys, tempfile
import numpy as np
from PIL import Image, ImageDraw
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
build = sys.argv[1] if len(sys.argv) > 1 else "build"
exe = os.path.join(build, "apps", "surf2d")
ex = os.path.join(root, "examples", "shading")
out = os.path.join(root, "docs", "images")
tmp = tempfile.mkdtemp()

def shade(name, size, option="--height"):
    png, flat = os.path.join(tmp, name + ".png"), os.path.join(tmp, name + "_flat.png")
    subprocess.run([exe, "shade", os.path.join(ex, name), "-o", png, "--flat", flat, option, str(size)],
                   check=True, stderr=subprocess.DEVNULL)
    return Image.open(flat).convert("RGB"), Image.open(png).convert("RGB")

# Before / after.
pairs = [shade(n, 260) for n in ["fig5_12_glossy.svg", "fig5_17_donut.json", "fig5_16_shade_tree.json"]]
h = max(max(a.height, b.height) for a, b in pairs)
w = sum(a.width + b.width + 24 for a, b in pairs)
sheet = Image.new("RGB", (w, h + 28), "white")
d = ImageDraw.Draw(sheet)
x = 0
for a, b in pairs:
    sheet.paste(a, (x, 0)); d.text((x + 6, h + 8), "flat regions (I)", fill="black")
    sheet.paste(b, (x + a.width + 4, 0)); d.text((x + a.width + 10, h + 8), "shaded (R)", fill="black")
    x += a.width + b.width + 24
sheet.save(os.path.join(out, "shading_before_after.png"))

# Scan lines of the profiles.
def srgb_to_L(rgb):
    c = rgb / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    y = lin @ np.array([0.2126729, 0.7151522, 0.0721750])
    f = np.where(y > (6 / 29) ** 3, np.cbrt(y), y / (3 * (6 / 29) ** 2) + 4 / 29)
    return 116 * f - 16

flat, shaded = shade("fig5_13_profiles.json", 600, "--width")
F, S = np.asarray(flat, float), np.asarray(shaded, float)
prof = json.load(open(os.path.join(ex, "fig5_13_profiles.json")))

def reference(d, z, t):
    ex_ = [2 * d[0] - d[1]] + d + [2 * d[3] - d[2]]
    ez = [2 * z[0] - z[1]] + z + [2 * z[3] - z[2]]
    xs, zs = [], []
    for u in np.linspace(0, 3, 600):
        j = min(2, int(u)); s = u - j; r = 1 - s
        b = [r ** 3 / 6, (3 * s ** 3 - 6 * s ** 2 + 4) / 6, (-3 * s ** 3 + 3 * s ** 2 + 3 * s + 1) / 6, s ** 3 / 6]
        xs.append(sum(b[k] * ex_[j + k] for k in range(4))); zs.append(sum(b[k] * ez[j + k] for k in range(4)))
    return np.interp(t, xs, zs, right=0)

fig, ax = plt.subplots(figsize=(7.5, 3.6), dpi=110)
for k, layer in enumerate(prof["layers"][1:]):
    curve = layer["curves"][1]
    y0 = curve["points"][0][1]
    rows = np.arange(int(y0), int(y0) + 125)
    L = srgb_to_L(S[rows, 300]) - srgb_to_L(F[rows, 300])
    a = {"extent": 115, "height": 42, "alpha2": 1.0, "beta2": 0.15, "alpha3": 0.0, "beta3": 0.4}
    a.update({kk: v for kk, v in curve["left"].items()})
    e, hgt = a["extent"], a["height"]
    dd = [0, a["beta2"] * e, a["beta3"] * e, e]
    zz = [hgt, a["alpha2"] * hgt, a["alpha3"] * hgt, 0]
    t = rows + 0.5 - y0
    line, = ax.plot(t, L, lw=2, label=curve["name"])
    ax.plot(t, reference(dd, zz, t), "--", color=line.get_color(), lw=1)
ax.set_xlabel("distance from the curve (px)")
ax.set_ylabel("R_L - I_L (CIELAB L)")
ax.set_title("Scan lines of fig5_13_profiles (solid: rendered, dashed: B-spline section of the column)", fontsize=9)
ax.axhline(0, color="grey", lw=0.5)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "shading_scanline.png"))
print("wrote", os.path.join(out, "shading_before_after.png"), "and", os.path.join(out, "shading_scanline.png"))
