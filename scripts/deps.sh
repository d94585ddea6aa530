#!/usr/bin/env bash
# Installs the Debian 12 packages basso needs to build, test and run — only those missing.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache git
  libeigen3-dev libopencv-dev libfftw3-dev
  libboost-dev libboost-system-dev
  nlohmann-json3-dev libmodbus-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-pil   # LinuxCNC's image-to-gcode (speed peer) runs on these
  mbpoll                              # an independent Modbus peer for the register-map test
  wrk curl sqlite3                    # HTTP benchmark and client, store inspection
  libcgal-dev libgmp-dev libmpfr-dev          # mesh repair (one CGAL translation unit)
  libassimp-dev assimp-testmodels opencv-doc  # mesh benchmark: assimp (the reader peer), real meshes
)
# LinuxCNC's rs274 interpreter and image-to-gcode; its recommends pull in a realtime kernel
# and a desktop, so it is installed without them.
lean_packages=(linuxcnc-uspace)

missing() {
  local out=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || out+=("$p")
  done
  echo "${out[@]:-}"
}

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

need=$(missing "${packages[@]}")
need_lean=$(missing "${lean_packages[@]}")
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
