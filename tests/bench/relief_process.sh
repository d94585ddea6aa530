#!/usr/bin/env bash
# Whole-process timing of `basso relief` on real photographs at 1024 x 1024 pixels (issue #12,
# docs/performance.md): decode, relief, 16-bit PNG + sidecar, process start and exit included.
#
#   tests/bench/relief_process.sh BUILD_DIR [OUT_DIR]
#   env: RUNS (default 11)
# The photographs, all colour JPEG q90 at 1024 x 1024 (written once into OUT_DIR by Pillow):
#   aloe       opencv-doc aloeL.jpg (1282 x 1110), the central 1024 x 1024 crop (native pixels)
#   retina     scikit-image retina.jpg (1411 x 1411), reduced
#   astronaut  scikit-image astronaut.png (512 x 512), enlarged
#   baboon     opencv-doc baboon.jpg (512 x 512), enlarged
# Each is timed with the defaults (`basso relief PHOTO -o OUT`: a 100 mm, 1001 x 1001 grid) and on
# a 1024 x 1024 grid (`--width-mm 102.3 --pitch-mm 0.1`), then `basso version`. Medians and
# minima of RUNS runs, wall and CPU (user + system, all threads). Needs opencv-doc,
# python3-skimage and python3-pil (scripts/deps.sh).
set -euo pipefail
build=${1:?usage: relief_process.sh BUILD_DIR [OUT_DIR]}
out=${2:-$(mktemp -d)}
mkdir -p "$out"
basso="$(cd "$build" && pwd)/cli/basso"
/usr/bin/python3 - "$out" <<'EOF'
import os, sys
from PIL import Image
out = sys.argv[1]
opencv = '/usr/share/doc/opencv-doc/examples/data/'
skimage = '/usr/lib/python3/dist-packages/skimage/data/'
def crop(im, n=1024):
    w, h = im.size
    left, top = (w - n) // 2, (h - n) // 2
    return im.crop((left, top, left + n, top + n))
photos = {
    'aloe': lambda: crop(Image.open(opencv + 'aloeL.jpg')),
    'retina': lambda: Image.open(skimage + 'retina.jpg').resize((1024, 1024), Image.LANCZOS),
    'astronaut': lambda: Image.open(skimage + 'astronaut.png').resize((1024, 1024), Image.LANCZOS),
    'baboon': lambda: Image.open(opencv + 'baboon.jpg').resize((1024, 1024), Image.LANCZOS),
}
for name, make in photos.items():
    path = os.path.join(out, name + '.jpg')
    if not os.path.exists(path):
        make().convert('RGB').save(path, quality=90)
EOF
RUNS=${RUNS:-11} /usr/bin/python3 - "$basso" "$out" <<'EOF'
import os, resource, statistics, subprocess, sys, time
basso, out = sys.argv[1], sys.argv[2]
runs = int(os.environ['RUNS'])
def timed(args):
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(args, stdout=subprocess.DEVNULL, check=True)
        walls.append((time.perf_counter() - start) * 1e3)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append((after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime) * 1e3)
    return statistics.median(walls), min(walls), statistics.median(cpus)
print('| photo | grid | wall median (ms) | wall min (ms) | CPU median (ms) |')
print('|---|---|---:|---:|---:|')
for name in ['aloe', 'retina', 'astronaut', 'baboon']:
    photo = os.path.join(out, name + '.jpg')
    for grid, extra in [('1001² (defaults)', []), ('1024²', ['--width-mm', '102.3', '--pitch-mm', '0.1'])]:
        w, m, c = timed([basso, 'relief', photo, '-o', os.path.join(out, 'relief')] + extra)
        print(f'| {name} | {grid} | {w:.1f} | {m:.1f} | {c:.1f} |')
w, m, c = timed([basso, 'version'])
print(f'| `basso version` | | {w:.1f} | {m:.1f} | {c:.1f} |')
print('load average:', open('/proc/loadavg').read().split()[:3])
EOF
