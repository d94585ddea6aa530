#!/usr/bin/env bash
# Whole-process side by side on photographs (issue #13, docs/performance.md): `basso toolpath`
# against LinuxCNC's image-to-gcode (the whole python process: start, imports, decode, convert,
# write), alternating in one run, then both programs' planned machine time, lengths and retracts
# from `basso simulate` on config/machines/grbl-defaults.json and hobby-router.json.
#
#   tests/bench/toolpath_photos.sh BUILD_DIR [OUT_DIR]
#   env: BASSO_RUNS (default 5), PEER_RUNS (default 3), PHOTOS (default "baboon building fruits"),
#        DIALECT (default linuxcnc), CORNERS (default 0.15: the "basso-corners" rows add
#        --corner-split-rad CORNERS; empty = no such rows)
# The job: the photograph resized to 1000 x 1000 (tests/bench/image_to_gcode_peer.py make-photo),
# 0.1 mm/px, 5 mm deep, 3 mm ball, stepover 0.5 mm, tolerance 0.01 mm, rows, zig-zag.
# Needs opencv-doc, python3-numpy, python3-pil, linuxcnc-uspace (scripts/deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: toolpath_photos.sh BUILD_DIR [OUT_DIR]}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
# shellcheck source=tests/bench/photo_bench_lib.sh
source "$root/tests/bench/photo_bench_lib.sh"
dialect=${DIALECT:-linuxcnc}

printf '| photo | tool | wall median (s) | CPU median (s) | bytes | planned grbl-defaults (s) | planned hobby-router (s) | cutting (mm) | rapid (mm) | retracts |\n'
printf '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n'
for photo in ${PHOTOS:-baboon building fruits}; do
  png=$(photo_png "$photo")
  : > "$out/$photo.basso.t"
  : > "$out/$photo.peer.t"
  : > "$out/$photo.corners.t"
  runs=$(( ${BASSO_RUNS:-5} > ${PEER_RUNS:-3} ? ${BASSO_RUNS:-5} : ${PEER_RUNS:-3} ))
  for ((i = 0; i < runs; i++)); do
    if ((i < ${BASSO_RUNS:-5})); then
      timed "$out/$photo.basso.t" "$basso" toolpath "$png" -o "$out/$photo.nc" --tool ball3 --quiet \
        --stepover-mm 0.5 --tolerance-mm 0.01 --dialect "$dialect" --depth-mm 5 --pitch-mm 0.1
      if [ -n "${CORNERS-0.15}" ]; then
        timed "$out/$photo.corners.t" "$basso" toolpath "$png" -o "$out/$photo.corners.nc" \
          --tool ball3 --quiet --stepover-mm 0.5 --tolerance-mm 0.01 --dialect "$dialect" \
          --depth-mm 5 --pitch-mm 0.1 --corner-split-rad "${CORNERS-0.15}"
      fi
    fi
    if ((i < ${PEER_RUNS:-3})); then
      timed "$out/$photo.peer.t" /usr/bin/python3 "$peer" run "$png" "$out/$photo.ngc" --depth-mm 5
    fi
  done
  whos="basso peer"
  [ -n "${CORNERS-0.15}" ] && whos="basso corners peer"
  for who in $whos; do
    prog="$out/$photo.nc"
    [ $who = peer ] && prog="$out/$photo.ngc"
    [ $who = corners ] && prog="$out/$photo.corners.nc"
    wall=$(awk '{print $1}' "$out/$photo.$who.t" | median)
    cpu=$(awk '{print $2}' "$out/$photo.$who.t" | median)
    read -r g cut rapid < <(planned "$prog" grbl-defaults)
    read -r h _ _ < <(planned "$prog" hobby-router)
    printf '| %s | %s | %s | %s | %s | %.0f | %.0f | %.0f | %.0f | %s |\n' "$photo" "$who" "$wall" "$cpu" \
      "$(stat -c %s "$prog")" "$g" "$h" "$cut" "$rapid" "$(retracts "$prog")"
  done
done
