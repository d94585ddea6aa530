#!/usr/bin/env bash
# The basso demo: installs what is missing, builds the release binaries, turns the bundled
# example pictures into reliefs — heightmap (PNG + JSON scale), STL solid and shaded preview — and
# then runs the whole service: bassod with the default config (one simulated GRBL router at 20x
# real time, SQLite in out/demo/bassod-data), submits the bundled example job, starts it and
# follows it to done. Ctrl-C stops everything cleanly (bassod gets SIGTERM: feed hold, persist).
# usage: scripts/demo.sh            (outputs go to out/demo/; BASSO_DEMO_PORT=8080 by default)
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/deps.sh
scripts/build.sh release

out=out/demo
mkdir -p "$out"
basso=build/release/cli/basso

echo
echo "== relief: examples/portrait.png → $out/portrait.*"
"$basso" relief examples/portrait.png -o "$out/portrait" \
  --width-mm 100 --pitch-mm 0.1 --depth-mm 4 --base-mm 2 --stl --preview

echo
echo "== relief with a mask (transparent background): examples/emblem.png → $out/emblem.*"
"$basso" relief examples/emblem.png -o "$out/emblem" \
  --width-mm 60 --pitch-mm 0.1 --depth-mm 3 --stl --preview

echo
echo "== relief: done. Look at $out/portrait-preview.png first; $out/portrait.stl opens in any STL viewer."

# --- the service: bassod + a simulated router ------------------------------------------------
port="${BASSO_DEMO_PORT:-8080}"
server="http://127.0.0.1:$port"
data="$out/bassod-data"
mkdir -p "$data"
bassod_pid=""
stop_bassod() {
  if [ -n "$bassod_pid" ] && kill -0 "$bassod_pid" 2>/dev/null; then
    kill -TERM "$bassod_pid"
    wait "$bassod_pid" || true
  fi
  bassod_pid=""
}
trap 'echo; echo "demo: interrupted, stopping bassod"; stop_bassod; exit 130' INT TERM
trap 'stop_bassod' EXIT

echo
echo "== bassod: config/bassod.json, data in $data, API at $server/api, web page at $server/"
build/release/server/bassod --config config/bassod.json --data-dir "$data" --listen "127.0.0.1:$port" \
  --port-file "$data/port" > "$data/bassod.log" 2>&1 &
bassod_pid=$!
for _ in $(seq 1 100); do
  [ -s "$data/port" ] && break
  kill -0 "$bassod_pid" 2>/dev/null || { cat "$data/bassod.log"; exit 3; }
  sleep 0.1
done
cat "$data/bassod.log"
curl -s "$server/api/machines" && echo

echo
echo "== submit examples/emblem.png with examples/emblem-job.json, start it, follow it to done"
"$basso" submit examples/emblem.png --spec examples/emblem-job.json --server "$server" --start --follow
job=$("$basso" jobs --server "$server" --limit 1 | awk '{print substr($1, 2)}')
"$basso" job "$job" --server "$server"

echo
echo "== artifacts of job $job ($data/jobs/$job/):"
ls -l "$data/jobs/$job/"
echo
echo "API: $server/api/jobs/$job   files: $server/api/jobs/$job/files/preview.png (see docs/api.md)"
echo "web page: $server/   (the queue; this job: $server/#/jobs/$job)"
if [ -t 0 ]; then
  echo "demo: done. bassod keeps running for you to explore the API; Ctrl-C stops it."
  wait "$bassod_pid" || true
else
  echo "demo: done."
fi
