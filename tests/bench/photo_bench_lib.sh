# Sourced by the photograph scripts (toolpath_photos.sh, waterline_roughing_photos.sh) after they
# set `root` (the source tree), `build` (a build dir) and `out` (where results go): the tools, the
# photographs and the helpers that time a process and read a program's planned time.
# shellcheck shell=bash disable=SC2154  # root, build, out: set by the sourcing script
basso="$build/cli/basso"
peer="$root/tests/bench/image_to_gcode_peer.py"
export BASSO_TOOLS="$root/config/tools.json"
data=/usr/share/doc/opencv-doc/examples/data

median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
# Runs "$@" under /usr/bin/time; appends "wall cpu" (s) to file $1.
timed() {
  local log=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$out/time.txt" "$@" > /dev/null
  awk '{print $1, $2 + $3}' "$out/time.txt" >> "$log"
}
planned() {  # program machine [tool, default ball3] -> "planned_s cutting_mm rapid_mm"
  "$basso" simulate "$1" --stock-mm 100x100x10 --tool "${3:-ball3}" --quiet \
    --machine "$root/config/machines/$2.json" --report "$out/report.json"
  /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(r["time_s"]["planned"], r["length_mm"]["cutting"], r["length_mm"]["rapid"])' "$out/report.json"
}
retracts() {  # G0 moves up to Z5 (safe Z) after the first
  grep -cE '^(G0 )?Z5(\.0+)?$|^G0 Z5(\.0+)?$' "$1" | awk '{print $1 - 1}'
}
photo_png() {  # name -> $out/name.png: the photograph resized to 1000 x 1000, made once
  local png="$out/$1.png"
  [ -f "$png" ] || /usr/bin/python3 "$peer" make-photo "$data/$1.jpg" "$png" 1000
  echo "$png"
}
