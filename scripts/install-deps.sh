#!/usr/bin/env bash
# Installs every Debian package that surf2d's build, tests, demo and benchmarks
# need. Idempotent: packages already present are skipped, and apt is not
# touched at all when nothing is missing. Run as root or with sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libopenmesh-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenvdb-dev libboost-iostreams-dev
  libtbb-dev
  libeigen3-dev
  libopencv-dev
  libcairo2-dev
  nlohmann-json3-dev libcli11-dev libpugixml-dev
  libpng-dev libstb-dev libopenexr-dev libdeflate-dev
  libjpeg-dev libtiff-dev libexiv2-dev
  python3-skimage opencv-doc  # photographs for the cornsweet tests, bench and README (not committed)
  python3-numpy python3-scipy python3-pil  # scripts/strokes-figures.sh (montages, the Fig. 8.5 pair)
  libglfw3-dev libglew-dev libgl-dev libegl-dev libgl1-mesa-dri libimgui-dev
  xvfb xauth
  poppler-utils mupdf-tools ghostscript inkscape
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang-14 libclang-rt-14-dev llvm-14  # make test-sanitize and make fuzz (ASan, UBSan, libFuzzer, llvm-symbolizer)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: missing packages (${missing[*]}); run as root or install sudo" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
