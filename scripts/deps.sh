#!/usr/bin/env bash
# Installs the Debian 12 packages basso needs to build, test and run — only those missing.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache git
  clang-format clang-tidy-19          # scripts/lint.sh (the format check runs in scripts/test.sh)
  clang-19 libclang-rt-19-dev         # the libFuzzer build of tests/fuzz (scripts/build.sh fuzz)
  libeigen3-dev libfftw3-dev
  libpng-dev libjpeg62-turbo-dev libtiff-dev libdeflate-dev   # picture codecs of basso_core
  libopencv-dev                       # only the relief benchmark's plain-OpenCV peer uses it
  libboost-dev libboost-system-dev
  nlohmann-json3-dev libmodbus-dev libsqlite3-dev
  libpq-dev postgresql-15             # the PostgreSQL job store (libpq) and its tests' real server
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-pil   # LinuxCNC's image-to-gcode (speed peer) runs on these
  mbpoll                              # an independent Modbus peer for the register-map test
  wrk curl sqlite3                    # HTTP benchmark and client, store inspection
  hyperfine                           # whole-process timings (docs/performance.md)
  libcgal-dev libgmp-dev libmpfr-dev          # mesh repair (one CGAL translation unit)
  libassimp-dev assimp-testmodels opencv-doc  # mesh benchmark: assimp (the reader peer), real meshes
)
# Real photographs for bench_relief_photos (portraits, animals, coins, a printed page, a
# building, a still life): opencv-doc's samples and scikit-image's data folder, the latter
# without its recommends.
photo_packages=(opencv-doc)
lean_photo_packages=(python3-skimage)
# LinuxCNC's rs274 interpreter and image-to-gcode; its recommends pull in a realtime kernel
# and a desktop, so it is installed without them.
# The browser tests of the web page (tests/ui): headless Chromium, its WebDriver and Selenium.
lean_packages=(linuxcnc-uspace chromium chromium-driver python3-selenium)

missing() {
  local out=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || out+=("$p")
  done
  echo "${out[@]:-}"
}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

need=$(missing "${packages[@]}" "${photo_packages[@]}")
need_lean=$(missing "${lean_packages[@]}" "${lean_photo_packages[@]}")
if [ -z "$need" ] && [ -z "$need_lean" ]; then
  echo "deps: all packages present"
  exit 0
fi

export DEBIAN_FRONTEND=noninteractive
echo "deps: installing:${need:+ $need}${need_lean:+ $need_lean}"
$SUDO apt-get update -qq
if [ -n "$need" ]; then
  # shellcheck disable=SC2086
  $SUDO apt-get install -y -qq $need
fi
if [ -n "$need_lean" ]; then
  # shellcheck disable=SC2086
  $SUDO apt-get install -y -qq --no-install-recommends $need_lean
fi
