#!/usr/bin/python3
"""Runs LinuxCNC's image-to-gcode (Debian package linuxcnc-uspace) on a heightmap picture without
its Tk dialog, for the side-by-side benchmark in tests/bench/toolpath.cpp.

    image_to_gcode_peer.py make-relief OUT.png [SIZE]     write the benchmark relief picture
    image_to_gcode_peer.py make-photo IN.jpg OUT.png [SIZE]  a photograph as a SIZE x SIZE
                                                          8-bit gray depth picture (bicubic)
    image_to_gcode_peer.py run IN.png OUT.ngc [options]   time convert(), print one JSON line

The job matches basso's bench: 0.1 mm/px, 3 mm ball, stepover 5 px, rows only (zig-zag),
tolerance 0.01 mm, depth 3 mm, white = stock top. Only convert() is timed (the picture is decoded
and the tool shape made before the clock starts), and the G-code goes to OUT.ngc.
With --roughing-offset-mm and --roughing-depth-mm (both > 0) it runs image-to-gcode's roughing
mode: the same tool and rows first rough the relief offset by that much, level by level that
deep, then the finishing pass (tests/bench/waterline_roughing_photos.sh).
Needs /usr/bin/python3 with python3-numpy and python3-pil (scripts/deps.sh).
"""
import argparse
import importlib.machinery
import importlib.util
import io
import json
import math
import sys
import time


def make_relief(path, size):
    """A deterministic relief picture: domes, a ridge, a raised plateau with steep walls, and a
    carving-like texture of 40 waves (wavelengths 1.5-15 mm at 0.1 mm/px), 8-bit gray (white =
    high)."""
    import numpy as np
    from PIL import Image
    y, x = np.mgrid[0:size, 0:size].astype(np.float64) / size
    v = 0.15 + 0.1 * np.sin(12 * math.pi * x) * np.cos(9 * math.pi * y)
    for cx, cy, r, a in [(0.3, 0.35, 0.18, 0.6), (0.7, 0.6, 0.22, 0.5), (0.45, 0.8, 0.1, 0.4)]:
        v += a * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * r * r))
    v += 0.3 * np.exp(-((x + y - 1.0) ** 2) / 0.002)             # a diagonal ridge
    rng = np.random.RandomState(3)
    for _ in range(40):
        k = 2 * math.pi * size / rng.uniform(15, 150)  # radians per unit of x, y
        a = rng.uniform(0, 2 * math.pi)
        v += rng.uniform(0.01, 0.03) * np.sin(k * (np.cos(a) * x + np.sin(a) * y) + rng.uniform(0, 6.3))
    v = np.where((abs(x - 0.75) < 0.1) & (abs(y - 0.2) < 0.08), 0.95, v)  # plateau, steep walls
    v = np.clip(v, 0, 1)
    Image.fromarray((v * 255 + 0.5).astype(np.uint8), mode="L").save(path)


def make_photo(source, path, size):
    """A real photograph as the job's depth picture: luminance, resized to size x size (bicubic),
    8-bit gray; both tools read this same file."""
    from PIL import Image
    Image.open(source).convert("L").resize((size, size), Image.BICUBIC).save(path)


def load_image_to_gcode(path):
    loader = importlib.machinery.SourceFileLoader("image_to_gcode", path)
    spec = importlib.util.spec_from_loader("image_to_gcode", loader)
    module = importlib.util.module_from_spec(spec)
    saved = sys.argv
    sys.argv = [path]  # the module computes its BASE from argv[0]
    try:
        loader.exec_module(module)
    finally:
        sys.argv = saved
    return module


def run(args):
    import numpy as np
    from PIL import Image
    i2g = load_image_to_gcode(args.image_to_gcode)
    im = Image.open(args.input).convert("L")
    w, h = im.size
    nim = np.asarray(im, dtype=np.float32).reshape((h, w)) / 255.0
    nim = nim * args.depth_mm - args.depth_mm  # white = 0 (stock top), black = -depth
    tool = i2g.make_tool_shape(i2g.ball_tool, args.tool_diameter_mm, args.pixel_mm)
    rows = i2g.Convert_Scan_Alternating()
    out = io.StringIO()
    saved = sys.stdout
    sys.stdout = out
    start = time.perf_counter()
    cpu_start = time.process_time()
    try:
        i2g.convert(nim, "G21", tool, args.pixel_mm, args.step_px, args.safety_mm,
                    args.tolerance_mm, args.feed, rows, None, False,
                    i2g.ArcEntryCut(args.plunge_feed, .125), args.rpm,
                    args.roughing_offset_mm, args.roughing_depth_mm, args.feed)
    finally:
        sys.stdout = saved
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu_start
    text = out.getvalue()
    with open(args.output, "w") as f:
        f.write(text)
    print(json.dumps({"seconds": seconds, "cpu_seconds": cpu_seconds, "bytes": len(text.encode()), "lines": text.count("\n"),
                      "width": w, "height": h}))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("make-relief")
    m.add_argument("output")
    m.add_argument("size", type=int, nargs="?", default=1000)
    ph = sub.add_parser("make-photo")
    ph.add_argument("source")
    ph.add_argument("output")
    ph.add_argument("size", type=int, nargs="?", default=1000)
    r = sub.add_parser("run")
    r.add_argument("input")
    r.add_argument("output")
    r.add_argument("--image-to-gcode", default="/usr/bin/image-to-gcode")
    r.add_argument("--pixel-mm", type=float, default=0.1)
    r.add_argument("--depth-mm", type=float, default=3.0)
    r.add_argument("--tool-diameter-mm", type=float, default=3.0)
    r.add_argument("--step-px", type=int, default=5)
    r.add_argument("--tolerance-mm", type=float, default=0.01)
    r.add_argument("--safety-mm", type=float, default=5.0)
    r.add_argument("--feed", type=float, default=1500.0)
    r.add_argument("--plunge-feed", type=float, default=400.0)
    r.add_argument("--rpm", type=int, default=18000)
    r.add_argument("--roughing-offset-mm", type=float, default=0.0)  # 0 = no roughing
    r.add_argument("--roughing-depth-mm", type=float, default=0.0)  # per roughing level
    a = p.parse_args()
    if a.cmd == "make-relief":
        make_relief(a.output, a.size)
    elif a.cmd == "make-photo":
        make_photo(a.source, a.output, a.size)
    else:
        run(a)


if __name__ == "__main__":
    main()
