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
basso="$build/cli/basso"
peer="$root/tests/bench/image_to_gcode_peer.py"
export BASSO_TOOLS="$root/config/tools.json"
data=/usr/share/doc/opencv-doc/examples/data
dialect=${DIALECT:-linuxcnc}

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
# Runs "$@" under /usr/bin/time; appends "wall cpu" (s) to file $1.
timed() {
  local log=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$out/time.txt" "$@" > /dev/null
  awk '{print $1, $2 + $3}' "$out/time.txt" >> "$log"
}
planned() {  # program machine -> "planned_s cutting_mm rapid_mm"
  "$basso" simulate "$1" --stock-mm 100x100x10 --tool ball3 --quiet \
    --machine "$root/config/machines/$2.json" --report "$out/report.json"
  /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(r["time_s"]["planned"], r["length_mm"]["cutting"], r["length_mm"]["rapid"])' "$out/report.json"
}
retracts() {  # G0 moves up to Z5 (safe Z) after the first
  grep -cE '^(G0 )?Z5(\.0+)?$|^G0 Z5(\.0+)?$' "$1" | awk '{print $1 - 1}'
}

printf '| photo | tool | wall median (s) | CPU median (s) | bytes | planned grbl-defaults (s) | planned hobby-router (s) | cutting (mm) | rapid (mm) | retracts |\n'
printf '|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n'
for photo in ${PHOTOS:-baboon building fruits}; do
  png="$out/$photo.png"
  [ -f "$png" ] || /usr/bin/python3 "$peer" make-photo "$data/$photo.jpg" "$png" 1000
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
