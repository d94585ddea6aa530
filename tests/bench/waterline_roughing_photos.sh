#!/usr/bin/env bash
# Waterline and roughing on photographs (issue #13, docs/performance.md "Session 9"): the whole
# `basso toolpath` process per job, then each program's planned machine time, lengths and retracts
# from `basso simulate` on config/machines/grbl-defaults.json and hobby-router.json; next to
# LinuxCNC's image-to-gcode in its roughing mode on the one job it can run (rough + finish).
#
#   tests/bench/waterline_roughing_photos.sh BUILD_DIR [OUT_DIR]
#   env: BASSO_RUNS (default 5), PEER_RUNS (default 1; 0 = no peer rows),
#        PHOTOS (default "baboon building fruits"), DIALECT (default linuxcnc)
# The photograph is resized to 1000 x 1000 (image_to_gcode_peer.py make-photo), 0.1 mm/px, 5 mm
# deep, tolerance 0.01 mm. Jobs:
#   waterline    3 mm ball, stepdown 0.5 mm, climb
#   rough-flat   rough, 1/8" flat end mill (flat3.175, stepover 1.2 mm), stepdown 1 mm, 0.3 mm left
#   rough+finish rough with the 3 mm ball (stepover 0.5 mm, stepdown 1 mm, 0.3 mm left), then the
#                raster finish of toolpath_photos.sh; the peer: image-to-gcode with roughing
#                offset 0.3 mm and roughing depth 1 mm (it roughs with the finishing tool and rows),
#                then its finish
# The exact gouge of every move is counted by bench_waterline_roughing (max_gouge_um).
# Needs opencv-doc, python3-numpy, python3-pil, linuxcnc-uspace (scripts/deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: waterline_roughing_photos.sh BUILD_DIR [OUT_DIR]}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
# shellcheck source=tests/bench/photo_bench_lib.sh
source "$root/tests/bench/photo_bench_lib.sh"
dialect=${DIALECT:-linuxcnc}

cat > "$out/rough_finish.json" << EOF
{"dialect": "$dialect", "tolerance_mm": 0.01, "operations": [
  {"strategy": "rough", "tool": "ball3", "stepdown_mm": 1, "stepover_mm": 0.5,
   "stock_to_leave_mm": 0.3, "cut": "zigzag"},
  {"strategy": "raster-x", "tool": "ball3", "stepover_mm": 0.5, "cut": "zigzag"}]}
EOF

job() {  # name png out -> the basso command line
  local common=(--quiet --depth-mm 5 --pitch-mm 0.1 --dialect "$dialect")
  case $1 in
    waterline) echo "$basso" toolpath "$2" -o "$3" "${common[@]}" --tolerance-mm 0.01 \
      --strategy waterline --tool ball3 --stepdown-mm 0.5 --cut climb ;;
    rough-flat) echo "$basso" toolpath "$2" -o "$3" "${common[@]}" --tolerance-mm 0.01 \
      --strategy rough --tool flat3.175 --stepdown-mm 1 --stock-to-leave-mm 0.3 ;;
    rough+finish) echo "$basso" toolpath "$2" -o "$3" "${common[@]}" --spec "$out/rough_finish.json" ;;
  esac
}

printf '| photo | job | who | wall median (s) | CPU median (s) | bytes | planned grbl-defaults (s) | planned hobby-router (s) | cutting (mm) | rapid (mm) | retracts |\n'
printf '|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n'
for photo in ${PHOTOS:-baboon building fruits}; do
  png=$(photo_png "$photo")
  for name in waterline rough-flat rough+finish; do
    prog="$out/$photo.$name.nc"
    : > "$out/$photo.$name.t"
    for ((i = 0; i < ${BASSO_RUNS:-5}; i++)); do
      # shellcheck disable=SC2046  # job prints one word per argument, none with spaces
      timed "$out/$photo.$name.t" $(job "$name" "$png" "$prog")
    done
    tool=ball3
    [ "$name" = rough-flat ] && tool=flat3.175
    wall=$(awk '{print $1}' "$out/$photo.$name.t" | median)
    cpu=$(awk '{print $2}' "$out/$photo.$name.t" | median)
    read -r g cut rapid < <(planned "$prog" grbl-defaults "$tool")
    read -r h _ _ < <(planned "$prog" hobby-router "$tool")
    printf '| %s | %s | basso | %s | %s | %s | %.0f | %.0f | %.0f | %.0f | %s |\n' "$photo" "$name" \
      "$wall" "$cpu" "$(stat -c %s "$prog")" "$g" "$h" "$cut" "$rapid" "$(retracts "$prog")"
  done
  if ((${PEER_RUNS:-1} > 0)); then
    prog="$out/$photo.rough.ngc"
    : > "$out/$photo.peer.t"
    for ((i = 0; i < ${PEER_RUNS:-1}; i++)); do
      timed "$out/$photo.peer.t" /usr/bin/python3 "$peer" run "$png" "$prog" --depth-mm 5 \
        --roughing-offset-mm 0.3 --roughing-depth-mm 1
    done
    wall=$(awk '{print $1}' "$out/$photo.peer.t" | median)
    cpu=$(awk '{print $2}' "$out/$photo.peer.t" | median)
    read -r g cut rapid < <(planned "$prog" grbl-defaults ball3)
    read -r h _ _ < <(planned "$prog" hobby-router ball3)
    printf '| %s | rough+finish | image-to-gcode | %s | %s | %s | %.0f | %.0f | %.0f | %.0f | %s |\n' \
      "$photo" "$wall" "$cpu" "$(stat -c %s "$prog")" "$g" "$h" "$cut" "$rapid" "$(retracts "$prog")"
  fi
done
