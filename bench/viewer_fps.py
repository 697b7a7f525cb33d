#!/usr/bin/env python3
"""The viewer's frame rate on a 50k-face model while the contraction plays.

Subdivides assets/bunny.obj 1:4 twice (3.7k -> 59k faces), starts its own Xvfb at SIZEx24, and
runs autocage-viewer at SIZE with a --script that opens the model, runs it to the net, plays the
contraction and times FRAMES frames with measure-fps; once with the default options, once with a
net vertex picked and the distance overlay on (the teaching view: the vertex's candidates, ring
and equation-1 terms drawn, the net coloured by its distance to the model), and once with
`set faces 300`, after a still case (the model alone, nothing playing) for reference. Prints a
Markdown table of the mean fps, the 5th-percentile fps (the rate 95% of the frames reach) and the
95th-percentile frame time. The viewer caps itself near 60 fps, so 60 is the ceiling. "new states
shown" counts the pipeline states (contraction iterations) that reached the screen during the
measurement: a high rate with few new states means the contraction barely moved. The machine's
load changes everything here: run it on a quiet machine and give `uptime` with the numbers.

usage: bench/viewer_fps.py [--frames 300] [--size 1024x768] [--levels 2] [--build DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scaling import read_obj, subdivide, write_ply  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (name, commands before run-to net, commands after it, play)
CASES = [
    ("model only, still", [], [], False),
    ("contraction playing, default options", [], [], True),
    ("contraction playing, vertex picked, distance overlay", [],
     ["pick 0", "overlay distance on"], True),
    ("contraction playing, set faces 300", ["set faces 300"], [], True),
]


def start_xvfb(size):
    """Starts Xvfb on a free display (it picks one and writes it to -displayfd)."""
    read_end, write_end = os.pipe()
    proc = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", f"{size}x24", "-nolisten", "tcp"],
        pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as f:
        display = f.readline().strip()
    if not display:
        proc.kill()
        sys.exit("error: Xvfb did not start")
    return proc, ":" + display


def run_case(viewer, model, size, frames, setup, after, play, out_dir, env):
    result = os.path.join(out_dir, "fps.json")
    if os.path.exists(result):
        os.remove(result)
    lines = setup + ["run-to net"] + after if play else list(setup)
    if play:
        lines += ["play", "wait-frames 20"]  # the first iterations' uploads settle
    else:
        lines += ["wait-frames 20"]
    lines += [f"measure-fps {frames} {result}", "quit"]
    script = os.path.join(out_dir, "s.txt")
    with open(script, "w") as f:
        f.write("\n".join(lines) + "\n")
    proc = subprocess.run([viewer, model, "--size", size, "--script", script], cwd=out_dir,
                          env=env, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0 or not os.path.exists(result):
        tail = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        return None, f"exit {proc.returncode}: {tail}"
    return json.load(open(result)), ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--size", default="1024x768")
    ap.add_argument("--levels", type=int, default=2)
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    args = ap.parse_args()
    viewer = os.path.join(os.path.abspath(args.build), "bin", "autocage-viewer")
    if not os.path.exists(viewer):
        sys.exit(f"error: {viewer} not found (build the autocage-viewer target)")

    with tempfile.TemporaryDirectory(prefix="viewer_fps.") as tmp:
        V, F = read_obj(os.path.join(ROOT, "assets", "bunny.obj"))
        for _ in range(args.levels):
            V, F = subdivide(V, F)
        model = os.path.join(tmp, f"bunny{args.levels}.ply")
        write_ply(model, V, F)

        xvfb, display = start_xvfb(args.size)
        env = dict(os.environ, DISPLAY=display, HOME=tmp)  # HOME: no recent-files list touched
        try:
            print(f"autocage-viewer at {args.size} on Xvfb ({display}), {len(F)}-face model, "
                  f"{args.frames} frames per case\n")
            print("| case | mean fps | p5 fps | p95 frame ms | slowest ms | frames playing "
                  "| new states shown |")
            print("|---|---:|---:|---:|---:|---:|---:|")
            for name, setup, after, play in CASES:
                r, error = run_case(viewer, model, args.size, args.frames, setup, after, play, tmp,
                                    env)
                if r is None:
                    print(f"| {name} | failed: {error} | | | | | |")
                    continue
                print(f"| {name} | {r['mean_fps']:.1f} | {r['p5_fps']:.1f} | {r['p95_ms']:.1f} | "
                      f"{r['max_ms']:.1f} | {r['playing_frames']}/{r['frames']} | {r['new_states']} |",
                      flush=True)
        finally:
            xvfb.terminate()
            xvfb.wait()


if __name__ == "__main__":
    main()
