#!/usr/bin/env python3
"""How autocage scales with the model's size.

Subdivides assets/bunny.obj 1:4 up to LEVELS times (3.7k -> 14.7k -> 59k -> 235k -> 940k faces),
runs `autocage generate MODEL -o CAGE --faces N --report R.json` on each, and prints a Markdown
table of faces against the time of each stage (from the report), the whole process's wall time and
its peak memory (max resident set size).

usage: bench/scaling.py [--levels 4] [--faces 300] [--build DIR]
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_obj(path):
    V, F = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                V.append(tuple(float(x) for x in p[1:4]))
            elif p[0] == "f":
                idx = [int(x.split("/")[0]) - 1 for x in p[1:]]
                for k in range(1, len(idx) - 1):
                    F.append((idx[0], idx[k], idx[k + 1]))
    return V, F


def subdivide(V, F):
    V = list(V)
    mid = {}

    def m(a, b):
        key = (a, b) if a < b else (b, a)
        if key not in mid:
            mid[key] = len(V)
            V.append(tuple((x + y) / 2 for x, y in zip(V[a], V[b])))
        return mid[key]

    out = []
    for a, b, c in F:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return V, out


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        f.writelines(f"{x!r} {y!r} {z!r}\n" for x, y, z in V)
        f.writelines(f"3 {a} {b} {c}\n" for a, b, c in F)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, default=4)
    ap.add_argument("--faces", type=int, default=300)
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "autocage")
    stages = ["bv", "tree", "hull", "net", "contract", "cage"]
    print(f"`autocage generate BUNNY_k --faces {args.faces}` ({os.cpu_count()} cores, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}, "
          f"load average {os.getloadavg()[0]:.1f} at the start)\n")
    print("| model faces | " + " | ".join(f"{s} s" for s in stages) +
          " | process wall s | peak memory MB | cage faces | valid |")
    print("| ---: " * (len(stages) + 5) + "|")
    V, F = read_obj(os.path.join(ROOT, "assets", "bunny.obj"))
    with tempfile.TemporaryDirectory() as tmp:
        for level in range(args.levels + 1):
            if level > 0:
                V, F = subdivide(V, F)
            model = os.path.join(tmp, f"bunny{level}.off")
            write_off(model, V, F)
            cage, report = os.path.join(tmp, "cage.obj"), os.path.join(tmp, "report.json")
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            start = time.monotonic()
            run = subprocess.run([exe, "generate", model, "-o", cage, "--faces", str(args.faces),
                                  "--report", report], capture_output=True, text=True)
            wall = time.monotonic() - start
            peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            peak_text = f"{peak / 1024:.0f}" if peak > before else f"<= {before / 1024:.0f}"
            if not os.path.exists(report):
                print(f"| {len(F):,} | FAILED: {run.stderr.strip().splitlines()[-1]} |")
                continue
            r = json.load(open(report))
            times = [r["stages"].get(s, {}).get("seconds", 0.0) for s in stages]
            valid = r.get("check", {}).get("valid", False)
            faces = r["stages"].get("cage", {}).get("faces", "?")
            print(f"| {len(F):,} | " + " | ".join(f"{t:.3f}" for t in times) +
                  f" | {wall:.2f} | {peak_text} | {faces} | {'yes' if valid else 'NO'} |")
            os.remove(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
